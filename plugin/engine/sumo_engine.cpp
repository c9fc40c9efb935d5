#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "model/junction.h"
#include "pipeline/vehicle_pipeline.h"

#include "attack/activation.h"
#include "engine/sumo_engine.h"
#include "session/run_options.h"
#include "engine/sumo/sumo_adapter.h"
#include "session/recorder.h"
#include "io/run_dir.h"
#include "io/sumo_scenario.h"
#include "session/summary.h"
#include "session/run_session.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/seeded_hash.h"

namespace accattack {

namespace {
// Speed mode for a controlled vehicle (SUMO docs, TraCI "speed mode"; SUMO-NOTES): SUMO's own
// safe speed (1), acceleration (2) and deceleration (4) limits off, so the controller owns car
// following; right of way at intersections (8) and braking for red lights (16) kept; bit 32
// ("disregard foes already inside the intersection") clear, so those foes bind too. A
// supervised controller adds bit 1 (SUMO's safe speed caps the command).
constexpr int kControlledSpeedMode = 16 | 8;
constexpr int kSafeSpeedBit = 1;
// Leader look-up distance for recording the true spacing of every vehicle [m].
constexpr double kMinLeaderLookup = 250.0;

std::string Num(double x) { return FormatNumber(x); }

// What acc-attack does with one vehicle, decided at its departure.
struct Driver {
  const AccController* controller = nullptr;
  const SensorAttack* attack = nullptr;
  std::optional<AttackActivation> activation;
  const SpeedProfile* profile = nullptr;
  bool taken_over = false;
  bool supervised = false;         // speed-mode bit 1: SUMO caps at its safe speed
  double commanded = -1.0;         // speed imposed for the end of the last step [m/s]
  JunctionLimits junction;         // the vType's decel and emergencyDecel
  int speed_mode = -1;             // as last set in SUMO
  std::uint64_t noise_key = 0;     // its sensor noise stream (<noise>)
  std::string leader;              // leader at the last step (detectors restart on a new one)
  std::optional<Observation> last_perceived;  // for a step hook
};

// An unsupervised controlled vehicle near or inside an intersection gets SUMO's safe speed
// (bit 1) too: SUMO's right-of-way model lets foes decide on the approach speed and arrival
// time a vehicle announces, so one that then speeds up into the junction at its own law's
// pace meets them inside (seen on the grid: OVRV alone had junction collisions with foes).
// "Near" is within the distance it needs to stop at its vType's decel plus this margin [m].
constexpr double kJunctionAreaMargin = 10.0;
// Lane lengths of this run's network, read once per lane (`cache` lives for one run: lane ids
// of another network may repeat with other lengths).
double LaneLength(SumoAdapter& sumo, const std::string& lane,
                  std::unordered_map<std::string, double>& cache) {
  auto it = cache.find(lane);
  if (it == cache.end()) it = cache.emplace(lane, sumo.LaneLength(lane)).first;
  return it->second;
}
bool InJunctionArea(const SumoVehicleState& st, double lane_length, double decel) {
  if (!st.lane.empty() && st.lane[0] == ':') return true;  // internal lane: inside
  const double to_end = lane_length - st.pos;
  return to_end < st.speed * st.speed / (2.0 * decel) + kJunctionAreaMargin;
}

// SUMO joins --output-prefix to the folder of the file that names each output (an absolute
// prefix "/run/" turns cross/tls.xml into cross//run/tls.xml). A prefix that first climbs to
// the root ("../" more times than any folder is deep; ".." of "/" is "/") and then descends to
// the run folder lands every output there, whichever file named it: the sumocfg's tripinfo and
// log, an additional file's detectors, edgeData and tls states. The config's own output-prefix
// is kept after it (it names files, "TIME" included).
std::string OutputPrefixInto(const std::filesystem::path& dir, const std::string& config_prefix) {
  const std::filesystem::path abs = std::filesystem::absolute(dir).lexically_normal();
  const std::string rel = abs.relative_path().string();
  if (rel.find("TIME") != std::string::npos) {
    throw InvalidInput("output folder " + abs.string() +
                       ": SUMO replaces \"TIME\" in its output prefix by a time stamp, so SUMO's "
                       "outputs cannot be put in a folder whose path contains TIME; choose another --out");
  }
  std::string prefix;
  for (int i = 0; i < 64; ++i) prefix += "../";
  return prefix + rel + "/" + config_prefix;
}

std::string JoinComma(const std::vector<std::filesystem::path>& files) {
  std::string out;
  for (const auto& f : files) out += (out.empty() ? "" : ",") + std::filesystem::absolute(f).string();
  return out;
}

// The first attack of the campaign that takes this ACC vehicle (at most one per vehicle).
const SensorAttack* AssignAttack(const AttackSet& set, const std::string& id,
                                 const std::string& vtype, std::map<const SensorAttack*, long>& taken) {
  for (const auto& a : set.attacks) {
    const AttackTargets& tg = a->targets();
    bool hit = false;
    if (!a->vehicles().empty()) {
      hit = std::find(a->vehicles().begin(), a->vehicles().end(), id) != a->vehicles().end();
    } else if (!tg.vtype.empty()) {
      hit = tg.vtype == vtype;
    } else if (tg.share >= 0.0) {
      hit = UniformFromId(static_cast<std::uint64_t>(tg.seed) ^ 0x5bd1e995ull, id) < tg.share;
    } else if (tg.count >= 0) {
      hit = taken[a.get()] < tg.count;
    }
    if (hit) {
      ++taken[a.get()];
      return a.get();
    }
  }
  return nullptr;
}

bool IsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace

nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = exp.step_length;
  RunSession session(exp, opt, dt, "sumo");
  const double end = session.end();
  const long steps = session.steps();

  double lookup = kMinLeaderLookup;
  for (const auto& [id, spec] : exp.controllers) {
    lookup = std::max(lookup, spec.controller->sensor_range_m());
  }

  const SumoScenario scenario = LoadSumoScenario(exp.sumo_config, exp.sumo_additional);
  // Vehicles the scenario defines (flows: about 50 each) for the size of the log.
  session.CheckOutputFits(static_cast<double>(
      std::max<size_t>(1, scenario.vehicles.size() + 50 * scenario.flow_ids.size())));
  session.CheckProfiles();

  session.Open();
  // SUMO's own outputs (those the sumocfg or its additional files name) go into DIR/sumo/.
  const std::filesystem::path sumo_out = session.staging() / "sumo";
  std::filesystem::create_directories(sumo_out);
  RunRecorder& rec = session.recorder();

  double t = 0.0;
  double t0 = 0.0;
  std::vector<std::string> loops;
  std::map<std::string, std::set<std::string>> loop_vehicles;
  long invalid_samples = 0;
  std::unordered_map<std::string, double> lane_lengths;
  bool stepping = false;  // failures before the first step leave no folder (bad input, load error)
  try {
    if (opt.connect) {
      sumo.Connect(opt.connect->first, opt.connect->second);
      if (opt.client_order) sumo.SetOrder(*opt.client_order);
    } else {
      std::vector<std::string> args{"-c", exp.sumo_config.string(),
                                    "--step-length", Num(dt),
                                    "--begin", "0",
                                    "--end", Num(end + 10 * dt),
                                    "--seed", std::to_string(exp.seed),
                                    "--collision.mingap-factor", "0",
                                    "--collision.action", "warn",
                                    "--no-step-log", "true",
                                    "--verbose", "false",
                                    "--duration-log.disable", "true",
                                    "--xml-validation", "never"};
      if (!opt.simulator_warnings) args.insert(args.end(), {"--no-warnings", "true"});
      args.insert(args.end(), {"--output-prefix", OutputPrefixInto(sumo_out, scenario.output_prefix)});
      if (!exp.sumo_additional.empty()) {
        args.insert(args.end(), {"--additional-files", JoinComma(scenario.additional_files)});
      }
      sumo.Start(args);
    }
    // vTypes named by the experiment or its attacks must exist once SUMO has loaded the
    // scenario (the up-front check cannot see files it could not read).
    {
      const std::vector<std::string> loaded = sumo.VehicleTypes();
      for (const auto& named : exp.vtypes_named) {
        if (std::find(loaded.begin(), loaded.end(), named.vehicle) == loaded.end()) {
          throw InvalidInput(named.where + ": vType '" + named.vehicle +
                             "' is not defined by the scenario " +
                             exp.sumo_config.string() + " (SUMO loaded " +
                             std::to_string(loaded.size()) + " vTypes)");
        }
      }
    }
    InstallInterruptHandlers();  // SUMO installs its own when it starts
    stepping = true;
    const SumoReadMode mode = opt.read_with_getters ? SumoReadMode::kGetters : SumoReadMode::kSubscriptions;
    loops = sumo.InductionLoops();

    std::map<std::string, Driver> drivers;
    std::map<std::string, double> decel;  // vType decel of each vehicle [m/s^2]
    std::map<const SensorAttack*, long> attack_taken;
    const bool progress = opt.progress && IsTerminal();
    auto last_progress = wall_start;
    t0 = sumo.Time();
    for (long k = 0; k <= steps; ++k) {
      session.ThrowIfInterrupted();
      sumo.Step();  // step k: departures and movement up to time t0 + k*dt
      t = t0 + static_cast<double>(k) * dt;
      const SumoStepEvents ev = sumo.Events();
      for (auto c : ev.collisions) {
        c.time = t;
        rec.RecordCollision(c);
      }
      for (const std::string& id : ev.departed) {
        std::string type = sumo.TypeOf(id);
        Driver d;
        if (const AccAssignment* rule = exp.AccRuleFor(id, type)) {
          if (!rule->set_type.empty() && rule->set_type != type) {
            sumo.SetType(id, rule->set_type);
            type = rule->set_type;
          }
          const ControllerSpec& spec = exp.controllers.at(rule->controller);
          d.controller = spec.controller.get();
          d.supervised = spec.sumo_supervisor;
          d.junction = {sumo.Decel(id), sumo.EmergencyDecel(id)};
          d.attack = AssignAttack(exp.attacks, id, type, attack_taken);
          d.noise_key = NoiseKey(static_cast<std::uint64_t>(exp.noise.seed), id);
          if (d.attack) d.activation.emplace(*d.attack, id, t);
        } else {
          d.profile = exp.ProfileFor(id);
        }
        if (mode == SumoReadMode::kSubscriptions) sumo.Watch(id, lookup);
        VehicleAggregate& agg = rec.Vehicle(id);
        agg.type = type;
        drivers.emplace(id, std::move(d));
        decel[id] = sumo.Decel(id);
      }
      for (const std::string& id : ev.teleported) {
        // A teleported vehicle leaves control: SUMO moves it, not the controller.
        auto it = drivers.find(id);
        if (it != drivers.end() && it->second.taken_over) sumo.Release(id);
        if (it != drivers.end()) drivers.erase(it);
        rec.Vehicle(id).teleported = true;
        rec.Vehicle(id).restart = true;  // the next sample starts a new segment
      }
      for (const std::string& id : ev.arrived) {
        rec.Vehicle(id).arrive = t;
        drivers.erase(id);
      }
      for (const auto& loop : loops) {
        for (auto& v : sumo.InductionLoopVehicles(loop)) loop_vehicles[loop].insert(std::move(v));
      }

      const bool apply = k < steps;  // the last sample is recorded, not acted on
      const std::map<std::string, SumoVehicleState> states = sumo.ReadAll(lookup, mode);
      std::map<std::string, NoiseDraw> falsify;  // this step's offsets from the step hook
      if (opt.step_hook && apply) {
        std::vector<StepObservation> obs;
        for (const auto& [id, st] : states) {
          auto dit = drivers.find(id);
          if (!st.valid || dit == drivers.end() || !dit->second.controller) continue;
          StepObservation o;
          o.vehicle = id;
          o.truth = {st.spacing, st.leader_speed - st.speed, st.speed, st.has_leader};
          if (dit->second.last_perceived) {
            o.last_perceived = *dit->second.last_perceived;
            o.has_last = true;
          }
          obs.push_back(std::move(o));
        }
        opt.step_hook(t, obs, falsify);
      }
      for (const auto& [id, st] : states) {
        if (!st.valid) {  // e.g. in a teleport: no state to record or to act on
          ++invalid_samples;
          continue;
        }
        TrajectoryRow row;
        row.t = t;
        row.vehicle = id;
        row.lane = st.lane;
        row.pos = st.pos;
        row.speed = st.speed;
        // A vehicle's first sample has no previous step: SUMO reports departSpeed / dt for a
        // vehicle inserted moving, which is not an acceleration (and overflows VT-Micro).
        // The same after a teleport: SUMO reports the jump as an acceleration (0 -> 33 m/s in a
        // step, seen on the freeway), which the vehicle never drove.
        const VehicleAggregate& seen = rec.Vehicle(id);
        row.accel = seen.samples == 0 || seen.restart ? 0.0 : st.accel;
        row.truth = {st.spacing, st.leader_speed - st.speed, st.speed, st.has_leader};
        auto dit = drivers.find(id);
        Driver* d = dit == drivers.end() ? nullptr : &dit->second;
        if (d && d->controller) {
          const bool on = d->attack && d->activation->Update(t, st.edge, row.truth);
          const auto fit = falsify.find(id);
          row.control = StepAccVehicle(
              *d->controller, dt, row.truth, d->attack, on,
              exp.noise.enabled() ? exp.noise.Draw(d->noise_key, k) : NoiseDraw{},
              fit == falsify.end() ? nullptr : &fit->second);
          d->last_perceived = row.control->perceived;
          if (!exp.detectors.empty()) {
            row.leader_changed = st.leader != d->leader;
            if (row.leader_changed) d->leader = st.leader;
          }
          row.controller = d->controller;
          row.attack = d->attack;
          row.supervised = d->supervised;
          const bool overridden = d->commanded >= 0.0 && st.speed < d->commanded - 1e-6;
          row.supervisor_intervened = d->supervised && overridden;
          row.sumo_override = !d->supervised && overridden;
          if (apply) {
            const bool near_junction =
                !d->supervised && InJunctionArea(st, LaneLength(sumo, st.lane, lane_lengths),
                                                  d->junction.decel_mps2);
            row.junction_supervised = near_junction;
            const int speed_mode =
                kControlledSpeedMode | (d->supervised || near_junction ? kSafeSpeedBit : 0);
            if (!d->taken_over || speed_mode != d->speed_mode) {
              sumo.TakeOver(id, speed_mode);
              d->taken_over = true;
              d->speed_mode = speed_mode;
            }
            // Junction stage: brake for a red or yellow signal ahead (model/junction.h).
            const double command = JunctionSpeed(row.control->next_speed, st.speed,
                                                 sumo.NextSignalOf(id), d->junction, dt);
            row.junction_braking = command < row.control->next_speed;
            sumo.SetSpeed(id, command);
            d->commanded = command;
          }
        } else if (d && d->profile && apply) {
          const double v = (*d->profile->speed)(t + dt);
          if (!std::isfinite(v) || v < 0.0) {
            throw InvalidInput(d->profile->where + ": speed profile gives " + Num(v) +
                               " m/s at t = " + Num(t + dt) + " s, expected a finite speed >= 0");
          }
          if (!d->taken_over) {
            sumo.TakeOver(id, kControlledSpeedMode);
            d->taken_over = true;
          }
          sumo.SetSpeed(id, v);
        }
        rec.Vehicle(id).time_loss_s = st.time_loss;
        session.Record(row, k, decel[id]);
      }
      if (progress) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_progress > std::chrono::seconds(1) || k == steps) {
          last_progress = now;
          const double wall = std::chrono::duration<double>(now - wall_start).count();
          std::fprintf(stderr, "\r  t = %8.1f s  vehicles %6zu  real-time factor %7.1fx ", t,
                       drivers.size(), wall > 0 ? (t - t0) / wall : 0.0);
          if (k == steps) std::fprintf(stderr, "\n");
        }
      }
    }

    sumo.Close();
  } catch (const std::exception& e) {
    if (!stepping) throw;  // nothing ran: no folder is left (the staging folder is removed)
    RunInfo failed;
    failed.transport = sumo.Transport();
    session.Fail(e, t, failed);
  }

  RunInfo info;
  info.engine = "sumo";
  info.transport = sumo.Transport();
  info.command_line = opt.command_line;
  info.simulated_begin = t0;
  info.simulated_end = t;
  for (const auto& loop : loops) info.detector_vehicles[loop] = static_cast<long>(loop_vehicles[loop].size());
  info.invalid_samples_dropped = invalid_samples;
  // Named vehicles that never departed (an attack on them never ran): warned and reported.
  std::set<std::string> reported;
  for (const auto& m : exp.mentions) {
    if (rec.vehicles().count(m.vehicle) || !reported.insert(m.vehicle).second) continue;
    info.never_departed.push_back(m);
    std::fprintf(stderr, "acc-attack: warning: %s: vehicle '%s' never departed in the run\n",
                 m.where.c_str(), m.vehicle.c_str());
  }
  std::error_code ec;
  if (std::filesystem::is_empty(sumo_out, ec)) std::filesystem::remove(sumo_out, ec);
  return session.Finish(info);
}

}  // namespace accattack
