// SUMO 1.15's own carFollowModel="CC" (Plexe's MSCFModel_CC) against acc-attack's Plexe laws
// (model/laws/ploeg_law.h, plexe_acc_law.h), in one embedded SUMO run: two platoons of a leader
// and 7 followers on the paper's road, 3 km apart, each leader's speed imposed (Plexe's
// sinusoidal leader, 100 km/h +- 10 km/h at 0.2 Hz, then a hard brake). Platoon a is driven by
// SUMO's CC model with its active controller set per vehicle (carFollowModel.ccac) and its
// predecessor's data fed each step (carFollowModel.ccpsa), as Plexe does; platoon b by the
// law through setSpeed(v + a dt) with speed mode 0, after the actuator limits SUMO's CC
// applies (maxNextSpeed and the engine's clamp: vType accel and decel). The engine's first
// order lag (tauEngine) is set to 0 in SUMO: acc-attack's laws have none (the lag belongs to
// the actuator stage, issue 32's actuatorLag). The test talks to libsumo directly, like
// sumo_laws_test.cpp.
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "model/actuator.h"
#include "model/laws/consensus_law.h"
#include "model/laws/flatbed_law.h"
#include "model/laws/path_law.h"
#include "model/laws/plexe_acc_law.h"
#include "model/laws/ploeg_law.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;

constexpr double kDt = 0.1;
constexpr int kFollowers = 7;
// vType of every vehicle (Plexe's examples: accel 2.5 is too low for the sinusoid's 3.5 m/s^2).
constexpr double kAccel = 5.0, kDecel = 9.0, kMinGap = 2.5, kLength = 4.0;
constexpr double kV0 = 100.0 / 3.6;  // the sinusoid's mean [m/s]
constexpr double kEnd = 70.0;        // [s]

// Plexe's sinusoidal leader (100 km/h + 10 km/h sin(2 pi 0.2 t)) for 40 s (8 periods, back at
// 100 km/h), then a hard brake at 8 m/s^2 to 5 m/s, held to the end.
double Profile(double t) {
  if (t < 40.0) return kV0 + 10.0 / 3.6 * std::sin(2.0 * std::numbers::pi * 0.2 * t);
  return std::max(5.0, kV0 - 8.0 * (t - 40.0));
}

struct Platoon {
  int controller = 4;            // Plexe::ACTIVE_CONTROLLER: 1 ACC, 4 PLOEG
  double spacing = 0.0;          // bumper to bumper at departure [m] (the law's equilibrium)
  double tau_engine = 0.0;       // vType tauEngine [s] (0: no lag; SUMO's default is 0.5)
  double actuator_lag = 0.0;     // platoon b's actuatorLag [s] (model/actuator.h; 0: none)
  double cc_desired_speed = 36;  // carFollowModel.ccds [m/s]
  bool beacons = true;           // platoon b's law receives its predecessor's beacons
  // Platoon b's law receives the platoon leader's (b0's) beacons; false: its predecessor's in
  // their place (a negative control for a law that reads the platoon leader).
  bool leader_beacons = true;
  // Consensus (controller 5): SUMO's default 8-car topology (every member's data fed, each
  // follower at its own index) instead of a platoon of two headed by the predecessor.
  bool consensus_default_topology = false;
};

std::string Routes(const Platoon& o) {
  const std::string common = "length=\"" + std::to_string(kLength) + "\" minGap=\"" +
                             std::to_string(kMinGap) + "\" accel=\"" + std::to_string(kAccel) +
                             "\" decel=\"" + std::to_string(kDecel) +
                             "\" emergencyDecel=\"9\" maxSpeed=\"50\" speedFactor=\"1\" "
                             "speedDev=\"0\" collisionMinGapFactor=\"0\"";
  std::string r = "<routes>\n";
  r += "  <vType id=\"cc\" carFollowModel=\"CC\" lanesCount=\"1\" tauEngine=\"" +
       std::to_string(o.tau_engine) + "\" " + common + "/>\n";
  r += "  <vType id=\"krauss\" carFollowModel=\"Krauss\" sigma=\"0\" " + common + "/>\n";
  r += "  <route id=\"r\" edges=\"road\"/>\n";
  for (const auto& [prefix, type, front] :
       {std::tuple{"a", "cc", 2500.0}, std::tuple{"b", "krauss", 5500.0}}) {
    for (int i = 0; i <= kFollowers; ++i) {
      const double pos = front - i * (o.spacing + kLength);
      r += "  <vehicle id=\"" + std::string(prefix) + std::to_string(i) + "\" type=\"" +
           (i == 0 ? "krauss" : type) + "\" route=\"r\" depart=\"0\" departPos=\"" +
           std::to_string(pos) + "\" insertionChecks=\"none\" departSpeed=\"" +
           std::to_string(kV0) + "\"/>\n";
    }
  }
  return r + "</routes>\n";
}

std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string Id(const char* prefix, int i) { return prefix + std::to_string(i); }

struct Outcome {
  double worst = 0.0;       // largest |v_a - v_b| over followers and samples [m/s]
  double lowest = 1e9;      // lowest speed of platoon a's followers [m/s]
  // Follower-steps where the law's command exceeded accel (SUMO's maxNextSpeed caps the speed,
  // so its memory keeps accel where the law keeps its command) or fell below -decel (SUMO's
  // engine clamps the acceleration, its memory keeps the command, as the law does).
  int above_accel = 0;
  int below_decel = 0;
  double min_spacing = 1e9; // platoon b's smallest bumper-to-bumper spacing [m]
};

// Platoon a's SUMO parameters (Plexe's per-vehicle API through libsumo).
void SetUpCcPlatoon(const Platoon& o) {
  for (int i = 1; i <= kFollowers; ++i) {
    const std::string id = Id("a", i);
    libsumo::Vehicle::setParameter(id, "carFollowModel.ccac", std::to_string(o.controller));
    libsumo::Vehicle::setParameter(id, "carFollowModel.ccds", Num(o.cc_desired_speed));
    // The predecessor's realised acceleration (what acc-attack's beacons carry), not its
    // controller's command.
    libsumo::Vehicle::setParameter(id, "carFollowModel.ccca", "0");
    if (o.controller == 5) {
      // Consensus: a_i is vehicle 1 of a platoon of two headed by its predecessor (the topology
      // the law's predecessor link feeds; docs/laws.md, "Consensus").
      const bool all = o.consensus_default_topology;
      libsumo::Vehicle::setParameter(id, "carFollowModel.ccps", all ? "8" : "2");
      libsumo::Vehicle::setParameter(id, "carFollowModel.ccvp", all ? std::to_string(i) : "1");
    }
  }
}

// Feeds a_i its predecessor's and its platoon leader's (a0's) state of the last step: speed,
// acceleration, x, y, time, controller acceleration, vx, vy, angle (MSCFModel_CC::setParameter,
// "ccpsa" and "cclsa"; Ploeg and the ACC read no leader data).
// Consensus' vehicle data (MSCFModel_CC::setParameter, "ccvd"): index, speed, acceleration, x,
// y, time, length, controller acceleration, vx, vy, angle; a_i's vehicle 0 is its predecessor,
// or, in SUMO's default topology, every a_j is vehicle j.
std::string ConsensusData(int index, const std::string& id, double t) {
  const double v = libsumo::Vehicle::getSpeed(id);
  const double a = libsumo::Vehicle::getAcceleration(id);
  const libsumo::TraCIPosition x = libsumo::Vehicle::getPosition(id);
  const double heading = libsumo::Vehicle::getAngle(id) * std::numbers::pi / 180.0;
  return std::to_string(index) + ":" + Num(v) + ":" + Num(a) + ":" + Num(x.x) + ":" + Num(x.y) +
         ":" + Num(t) + ":" + Num(kLength) + ":" + Num(a) + ":" + Num(v * std::sin(heading)) +
         ":" + Num(v * std::cos(heading)) + ":" + Num(libsumo::Vehicle::getAngle(id));
}

void FeedConsensusData(const Platoon& o, double t) {
  for (int i = 1; i <= kFollowers; ++i) {
    if (!o.consensus_default_topology) {
      libsumo::Vehicle::setParameter(Id("a", i), "carFollowModel.ccvd",
                                     ConsensusData(0, Id("a", i - 1), t));
      continue;
    }
    for (int j = 0; j <= kFollowers; ++j) {
      if (j != i) {
        libsumo::Vehicle::setParameter(Id("a", i), "carFollowModel.ccvd", ConsensusData(j, Id("a", j), t));
      }
    }
  }
}

void FeedPredecessors(double t) {
  const auto data = [t](const std::string& id) {
    const double v = libsumo::Vehicle::getSpeed(id);
    const double a = libsumo::Vehicle::getAcceleration(id);
    return Num(v) + ":" + Num(a) + ":0:0:" + Num(t) + ":" + Num(a) + ":0:0:0";
  };
  const std::string leader = data("a0");
  for (int i = 1; i <= kFollowers; ++i) {
    libsumo::Vehicle::setParameter(Id("a", i), "carFollowModel.ccpsa", data(Id("a", i - 1)));
    libsumo::Vehicle::setParameter(Id("a", i), "carFollowModel.cclsa", leader);
  }
}

Outcome RunPlatoons(const Platoon& o, const CarFollowingLaw& law) {
  TempDir dir("plexe-laws");
  WriteText(dir / "r.rou.xml", Routes(o));
  libsumo::Simulation::start({"sumo", "-n", (SourceDir() / "scenarios/paper/paper.net.xml").string(),
                              "-r", (dir / "r.rou.xml").string(), "--step-length", "0.1",
                              "--collision.action", "warn", "--no-step-log", "true"});
  libsumo::Simulation::step();  // insertion
  EXPECT_EQ(libsumo::Vehicle::getIDCount(), 2 * (kFollowers + 1)) << "insertion was delayed";
  for (int i = 0; i <= kFollowers; ++i) libsumo::Vehicle::setSpeedMode(Id("b", i), 0);
  libsumo::Vehicle::setSpeedMode("a0", 0);
  SetUpCcPlatoon(o);
  std::vector<std::unique_ptr<LawState>> memory(kFollowers + 1);
  for (auto& m : memory) m = law.NewState();
  Outcome out;
  for (double t = kDt; t < kEnd; t += kDt) {
    for (const char* leader : {"a0", "b0"}) libsumo::Vehicle::setSpeed(leader, Profile(t));
    FeedPredecessors(libsumo::Simulation::getTime());
    if (o.controller == 5) FeedConsensusData(o, libsumo::Simulation::getTime());
    for (int i = 1; i <= kFollowers; ++i) {
      const std::string id = Id("b", i);
      const std::string pred = Id("b", i - 1);
      const double v = libsumo::Vehicle::getSpeed(id);
      const double vl = libsumo::Vehicle::getSpeed(pred);
      const double s = libsumo::Vehicle::getLeader(id, 1000.0).second + kMinGap;
      out.min_spacing = std::min(out.min_spacing, s);
      // The beacon: the predecessor's speed and realised acceleration of the last step.
      const V2vInput beacon =
          o.beacons ? V2vInput{true, vl, libsumo::Vehicle::getAcceleration(pred), 0.0} : V2vInput{};
      const std::string head = o.leader_beacons ? "b0" : pred;
      const V2vInput head_beacon{o.beacons, libsumo::Vehicle::getSpeed(head),
                                 libsumo::Vehicle::getAcceleration(head), 0.0};
      const LawInput in{
          {s, vl - v, v, true}, libsumo::Vehicle::getAcceleration(id), beacon, head_beacon};
      const double u = law.Step(in, memory[static_cast<size_t>(i)].get());
      if (u > kAccel) ++out.above_accel;
      if (u < -kDecel) ++out.below_decel;
      // The actuator stage (model/actuator.h, as the pipeline runs it): SUMO's CC caps the next
      // speed at v + accel dt (maxNextSpeed), its engine lags and clamps the acceleration to
      // [-decel, accel]; then max(0, v + a dt).
      ActuatorLimits lim;
      lim.accel_max = kAccel;
      lim.decel_max = kDecel;
      lim.speed_max = 50.0;
      lim.lag_s = o.actuator_lag;
      const double a = LaggedAccel(u, libsumo::Vehicle::getAcceleration(id), v, kDt, lim);
      libsumo::Vehicle::setSpeed(id, std::max(0.0, v + kDt * a));
    }
    libsumo::Simulation::step();
    for (int i = 1; i <= kFollowers; ++i) {
      const double va = libsumo::Vehicle::getSpeed(Id("a", i));
      out.lowest = std::min(out.lowest, va);
      out.worst = std::max(out.worst, std::fabs(va - libsumo::Vehicle::getSpeed(Id("b", i))));
    }
  }
  libsumo::Simulation::close();
  return out;
}

void Print(const char* what, const Outcome& r) {
  std::printf("%s: max |dv| = %.3g m/s, lowest follower speed %.2f m/s, min spacing %.2f m, "
              "commands above accel %d, below -decel %d\n",
              what, r.worst, r.lowest, r.min_spacing, r.above_accel, r.below_decel);
}

PloegParams PloegDefaults() {
  PloegParams p;  // MSCFModel_CC's defaults: h 0.5, kp 0.2, kd 0.7
  p.min_gap = kMinGap;
  p.step_s = kDt;
  return p;
}

TEST(PlexeLaws, PloegDrivesLikeSumosCcModelOnASinusoidAndAHardBrake) {
  const PloegLaw law(PloegDefaults());
  Platoon o;
  o.controller = 4;
  o.spacing = law.EquilibriumSpacing(kV0);
  const Outcome r = RunPlatoons(o, law);
  Print("Ploeg", r);
  EXPECT_LT(r.worst, 0.05);
  // The comparison covers the brake (the followers went down to the leader's 5 m/s), and no
  // command exceeded accel (where SUMO's memory would keep the capped value).
  EXPECT_LT(r.lowest, 5.5);
  EXPECT_EQ(r.above_accel, 0);
  // Negative control 1: without the beacons (the law's documented fallback, a_p = 0).
  o.beacons = false;
  const Outcome blind = RunPlatoons(o, law);
  Print("Ploeg without beacons", blind);
  EXPECT_GT(blind.worst, 0.05);
  // Negative control 2: SUMO's default engine lag (tauEngine 0.5 s), which the law has not.
  o.beacons = true;
  o.tau_engine = 0.5;
  const Outcome lag = RunPlatoons(o, law);
  Print("Ploeg against SUMO with tauEngine 0.5", lag);
  EXPECT_GT(lag.worst, 0.05);
  // With actuatorLag="0.5" the actuator stage is SUMO's engine, but behind the lag Ploeg's
  // commands exceed accel (and, where the followers stop, -v / dt): there SUMO's memory keeps
  // the capped command (finalizeSpeed: controllerAcceleration), the law its own, and the two
  // platoons part (a measured difference, docs/laws.md, not an agreement).
  o.actuator_lag = 0.5;
  const Outcome lagged = RunPlatoons(o, law);
  Print("Ploeg with actuatorLag 0.5 against SUMO with tauEngine 0.5", lagged);
  EXPECT_GT(lagged.above_accel, 0);
  EXPECT_LT(lagged.worst, lag.worst);
}

TEST(PlexeLaws, PlexeAccDrivesLikeSumosCcModelOnASinusoidAndAHardBrake) {
  PlexeAccParams p;  // MSCFModel_CC's defaults: h 1.5, lambda 0.1, kp 1, ccAccel/ccDecel 1.5
  p.min_gap = kMinGap;
  p.cc.desired_speed = 36.0;
  const PlexeAccLaw law(p);
  Platoon o;
  o.controller = 1;
  o.spacing = law.EquilibriumSpacing(kV0);
  o.cc_desired_speed = p.cc.desired_speed;
  const Outcome r = RunPlatoons(o, law);
  Print("PlexeACC", r);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(r.lowest, 5.5);
  // Negative control: Rajamani's law without Plexe's hard-coded 2 m standstill distance.
  PlexeAccParams no_standstill = p;
  no_standstill.standstill_gap = 0.0;
  const Outcome off = RunPlatoons(o, PlexeAccLaw(no_standstill));
  Print("PlexeACC without the 2 m", off);
  EXPECT_GT(off.worst, 0.05);
}

// PATH (Plexe::CACC, ccac 2) with MSCFModel_CC's defaults: C1 0.5, xi 1, omegaN 0.2, 5 m.
TEST(PlexeLaws, PathDrivesLikeSumosCcModelOnASinusoidAndAHardBrake) {
  PathParams p;
  p.acc.min_gap = kMinGap;
  const PathLaw law(p);
  Platoon o;
  o.controller = 2;
  o.spacing = law.EquilibriumSpacing(kV0);
  const Outcome r = RunPlatoons(o, law);
  Print("PATH", r);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(r.lowest, 5.5);
  // Negative control: the predecessor's beacon in place of the platoon leader's.
  o.leader_beacons = false;
  const Outcome pred = RunPlatoons(o, law);
  Print("PATH with the predecessor as its platoon leader", pred);
  EXPECT_GT(pred.worst, 0.05);
}

// Flatbed (Plexe::FLATBED, ccac 6) with MSCFModel_CC's defaults: ka 2.4, kv 0.6, kp 12, h 4,
// d 5, behind SUMO's default engine lag (tauEngine 0.5 s; the law with actuatorLag 0.5). Without
// a lag the controller is unstable at 0.1 s steps (u_k = -2.4 a_{k-1} + ...: |-2.4| > 1), a
// limit cycle between the actuator's bounds in which the two platoons part.
TEST(PlexeLaws, FlatbedDrivesLikeSumosCcModelOnASinusoidAndAHardBrake) {
  FlatbedParams p;
  p.acc.min_gap = kMinGap;
  const FlatbedLaw law(p);
  Platoon o;
  o.controller = 6;
  o.spacing = law.EquilibriumSpacing(kV0);
  o.tau_engine = 0.5;
  o.actuator_lag = 0.5;
  const Outcome r = RunPlatoons(o, law);
  Print("Flatbed (lag 0.5)", r);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(r.lowest, 5.5);
  o.tau_engine = o.actuator_lag = 0.0;
  const Outcome unlagged = RunPlatoons(o, law);
  Print("Flatbed without a lag", unlagged);
  EXPECT_GT(unlagged.above_accel, 100);  // the limit cycle
  o.tau_engine = o.actuator_lag = 0.5;
  o.leader_beacons = false;
  const Outcome pred = RunPlatoons(o, law);
  Print("Flatbed with the predecessor as its platoon leader", pred);
  EXPECT_GT(pred.worst, 0.05);
}

// Consensus (Plexe::CONSENSUS, ccac 5) with MSCFModel_CC's defaults for the vehicle behind the
// platoon's head (b 1800, K 460, h 0.8, 15 m): each follower of platoon a runs it as vehicle 1
// of a platoon of two headed by its predecessor, platoon b's law on its predecessor's beacon.
TEST(PlexeLaws, ConsensusDrivesLikeSumosCcModelOnASinusoidAndAHardBrake) {
  ConsensusParams p;
  p.acc.min_gap = kMinGap;
  p.step_s = kDt;
  const ConsensusLaw law(p);
  Platoon o;
  o.controller = 5;
  o.spacing = law.EquilibriumSpacing(kV0);
  const Outcome r = RunPlatoons(o, law);
  Print("Consensus", r);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(r.lowest, 5.5);
  EXPECT_EQ(r.above_accel, 0);
  // Negative control 1: without the one-step position prediction (dt = 0 in the law).
  ConsensusParams unpredicted = p;
  unpredicted.step_s = 1e-9;
  const Outcome off = RunPlatoons(o, ConsensusLaw(unpredicted));
  Print("Consensus without the one-step prediction", off);
  EXPECT_GT(off.worst, 0.05);
  // Negative control 2: without beacons (the documented fallback, Plexe's ACC).
  o.beacons = false;
  const Outcome blind = RunPlatoons(o, law);
  Print("Consensus without beacons", blind);
  EXPECT_GT(blind.worst, 0.05);
  // SUMO's default 8-car topology (K[i][0] = 80 on the distance to the head for i >= 2, which
  // no beacon of ours can feed: docs/laws.md, "Consensus") is another controller.
  o.beacons = true;
  o.consensus_default_topology = true;
  const Outcome full = RunPlatoons(o, law);
  Print("Consensus against SUMO's default 8-car topology", full);
  EXPECT_GT(full.worst, 0.05);
}

}  // namespace
}  // namespace accattack
