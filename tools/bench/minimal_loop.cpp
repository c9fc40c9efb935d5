// Minimal external ACC controller (issue 12, the "minimal loop" floor): no recording, no checks
// beyond what the control law needs. Each step: Simulation::step(); a seeded hash of each new
// departure's id decides control (the same draw as acc-attack's <acc share= seed=>); controlled
// vehicles are switched to --acc-type and subscribed to VAR_SPEED and VAR_LEADER (200 m); the
// OVRV law a = k1*(s - eta - tau*v) + k2*dv (no leader within 200 m: a = 0.4*(cruise - v)), clamped
// to [-2.5, 1.4], is imposed with setSpeed(max(0, v + a*dt)) in speed mode 25. Humans are not
// subscribed: a human leader's speed is read with one getSpeed call.
// --read-all getters|subscriptions (default none): the equal-work variant, which also reads
// every vehicle's speed and acceleration each step (the work acc-attack does for its network
// metrics): by two getter calls per vehicle, or by subscribing every vehicle to both. The live
// vehicles are tracked from departures and arrivals (no getIDList per step).
// Usage: minimal_loop [--share 0.2] [--seed 7] [--acc-type acc] [--cruise 30]
//                     [--read-all none|getters|subscriptions] -- SUMO_ARGS...
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_map>
#include <vector>
#ifdef MINIMAL_LOOP_TRACI
#include <libsumo/libtraci.h>
namespace api = libtraci;
#else
#include <libsumo/libsumo.h>
namespace api = libsumo;
#endif

// Uniform in [0, 1) from (seed, id): FNV-1a, then splitmix64 (plugin/util/seeded_hash.h).
static double UniformFromId(std::uint64_t seed, const std::string& id) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : id) h = (h ^ c) * 1099511628211ull;
  std::uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

int main(int argc, char** argv) {
  double share = 0.2;
  std::uint64_t seed = 7;
  std::string acc_type = "acc";
  double cruise = 30.0;  // OVRV cruiseSpeed (the controller's speedMax) [m/s]
  std::string read_all = "none";
  std::vector<std::string> cmd{"sumo"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") { cmd.insert(cmd.end(), argv + i + 1, argv + argc); break; }
    if (i + 1 >= argc) { std::fprintf(stderr, "minimal_loop: %s needs a value\n", a.c_str()); return 2; }
    if (a == "--share") share = std::atof(argv[++i]);
    else if (a == "--seed") seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--acc-type") acc_type = argv[++i];
    else if (a == "--cruise") cruise = std::atof(argv[++i]);
    else if (a == "--read-all") read_all = argv[++i];
    else { std::fprintf(stderr, "usage: minimal_loop [--share S] [--seed N] [--acc-type T] [--cruise V] [--read-all none|getters|subscriptions] -- SUMO_ARGS\n"); return 2; }
  }
  if (read_all != "none" && read_all != "getters" && read_all != "subscriptions") {
    std::fprintf(stderr, "minimal_loop: --read-all %s: expected none, getters or subscriptions\n", read_all.c_str());
    return 2;
  }
  constexpr double k1 = 0.02, k2 = 0.13, eta = 21.51, tau = 1.71, range = 200.0;
  const auto wall0 = std::chrono::steady_clock::now();
  if (!std::getenv("SUMO_HOME")) setenv("SUMO_HOME", "/usr/share/sumo", 0);
  api::Simulation::start(cmd);
  const double dt = api::Simulation::getDeltaT();
  const double end = api::Simulation::getEndTime();
  const double min_gap = api::VehicleType::getMinGap(acc_type);  // every controlled vehicle's
  const libsumo::TraCIResults leader_param{{libsumo::VAR_LEADER, std::make_shared<libsumo::TraCIDouble>(range)}};
  long steps = 0, controlled = 0, departed = 0, leader_getters = 0;
  // --read-all: the live vehicles (index by id for arrivals only) and a checksum of what was read.
  std::vector<std::string> live;
  std::unordered_map<std::string, size_t> live_index;
  double checksum = 0.0;
  long reads = 0;
  while (end < 0 ? api::Simulation::getMinExpectedNumber() > 0 : api::Simulation::getTime() < end - 0.5 * dt) {
    api::Simulation::step();
    ++steps;
    if (read_all != "none") {
      for (const std::string& id : api::Simulation::getArrivedIDList()) {
        const auto it = live_index.find(id);
        if (it == live_index.end()) continue;
        const size_t i = it->second;
        live_index.erase(it);
        if (i + 1 != live.size()) {
          live[i] = std::move(live.back());
          live_index[live[i]] = i;
        }
        live.pop_back();
      }
    }
    for (const std::string& id : api::Simulation::getDepartedIDList()) {
      ++departed;
      if (read_all != "none") {
        live_index[id] = live.size();
        live.push_back(id);
      }
      if (UniformFromId(seed, id) >= share) {
        if (read_all == "subscriptions") {
          api::Vehicle::subscribe(id, {libsumo::VAR_SPEED, libsumo::VAR_ACCELERATION});
        }
        continue;
      }
      ++controlled;
      api::Vehicle::setType(id, acc_type);
      api::Vehicle::setSpeedMode(id, 25);  // safe speed (1) + right of way (8) + red lights (16)
      if (read_all == "subscriptions") {
        api::Vehicle::subscribe(id, {libsumo::VAR_SPEED, libsumo::VAR_LEADER, libsumo::VAR_ACCELERATION},
                                libsumo::INVALID_DOUBLE_VALUE, libsumo::INVALID_DOUBLE_VALUE, leader_param);
      } else {
        api::Vehicle::subscribe(id, {libsumo::VAR_SPEED, libsumo::VAR_LEADER}, libsumo::INVALID_DOUBLE_VALUE,
                                libsumo::INVALID_DOUBLE_VALUE, leader_param);
      }
    }
    if (read_all == "getters") {
      for (const std::string& id : live) {
        checksum += api::Vehicle::getSpeed(id) + api::Vehicle::getAcceleration(id);
        ++reads;
      }
    }
    const libsumo::SubscriptionResults all = api::Vehicle::getAllSubscriptionResults();
    if (read_all == "subscriptions") {
      for (const auto& [id, res] : all) {
        const auto sp = res.find(libsumo::VAR_SPEED), ac = res.find(libsumo::VAR_ACCELERATION);
        if (sp == res.end() || ac == res.end()) continue;
        checksum += static_cast<const libsumo::TraCIDouble*>(sp->second.get())->value +
                    static_cast<const libsumo::TraCIDouble*>(ac->second.get())->value;
        ++reads;
      }
    }
    for (const auto& [id, res] : all) {
      const auto sp = res.find(libsumo::VAR_SPEED), ld = res.find(libsumo::VAR_LEADER);
      if (sp == res.end() || ld == res.end()) continue;  // a human (--read-all subscriptions)
      const double v = static_cast<const libsumo::TraCIDouble*>(sp->second.get())->value;
      if (v < 0.0) continue;  // INVALID_DOUBLE_VALUE, e.g. while teleporting
      const auto* leader = dynamic_cast<const libsumo::TraCIRoadPosition*>(ld->second.get());
      double a = 0.4 * (cruise - v);
      if (leader != nullptr && !leader->edgeID.empty() && leader->pos + min_gap <= range) {
        const double s = leader->pos + min_gap;  // gap + own minGap: bumper to bumper
        const auto lit = all.find(leader->edgeID);  // the leader's id travels in edgeID
        double vl;
        if (lit != all.end() && lit->second.count(libsumo::VAR_SPEED)) {
          vl = static_cast<const libsumo::TraCIDouble*>(lit->second.at(libsumo::VAR_SPEED).get())->value;
        } else {
          vl = api::Vehicle::getSpeed(leader->edgeID);
          ++leader_getters;
        }
        a = k1 * (s - eta - tau * v) + k2 * (vl - v);
      }
      a = std::clamp(a, -2.5, 1.4);
      api::Vehicle::setSpeed(id, std::max(0.0, v + a * dt));
    }
  }
  api::Simulation::close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("read_all %s\nvehicle_reads %ld\nchecksum %.6g\n", read_all.c_str(), reads, checksum);
  std::printf("transport %s\nsteps %ld\ndeparted %ld\ncontrolled %ld (%.1f %%)\nleader_getSpeed_calls %ld\nwall_s %.3f\n",
#ifdef MINIMAL_LOOP_TRACI
              "libtraci",
#else
              "libsumo",
#endif
              steps, departed, controlled, departed ? 100.0 * controlled / departed : 0.0, leader_getters, wall);
  return 0;
}
