// Message attacks on the V2V channel (issue 32), on embedded SUMO, TraCI and the ODE engine:
// the CACC platoon of scenarios/platoon with a 0.1 s beacon latency and p4 attacked from 40 s
// to 100 s. What the law was fed (ControlStep::v2v_perceived: the trajectories' beacon_speed_mps
// and beacon_age_s columns) and what the crosscheck detector read (Detector::BeaconsRead: the
// beacons that arrived at the step) are compared with the sender p3's own speed samples. And
// the attack file's refusals, each with file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "channel/v2v_channel.h"
#include "engine/engine_factory.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "session/run_options.h"
#include "session/run_session.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;

constexpr double kDt = 0.1;
constexpr long kLatencySteps = 1;  // beaconLatency 0.1 s

std::filesystem::path Platoon() { return SourceDir() / "scenarios" / "platoon"; }

// SUMO's CACC of scenarios/platoon/experiment.xml with a 0.1 s law link.
constexpr const char* kCacc =
    "model=\"CACC\" tau=\"0.6\" minGap=\"2.5\" length=\"5\" tauCACCToACC=\"1.0\"";
// experiment_expression.xml's law: a = ka al + kv dv + ks (s - s0 - h v), an ACC fallback.
constexpr const char* kExpression =
    "model=\"expression\" accel=\"ka*al + kv*dv + ks*(s - s0 - h*v)\" "
    "fallback=\"ks*(s - s0 - 1.2*v) + kv*dv\" parameters=\"ka=0.8 kv=0.7 ks=0.2 s0=2.5 h=0.6\"";
// experiment_path.xml's PATH (it reads its predecessor's and its platoon leader's beacons).
constexpr const char* kPath =
    "model=\"PATH\" c1=\"0.5\" xi=\"1\" omegaN=\"0.2\" constSpacing=\"5\" minGap=\"2.5\"";

// The platoon of scenarios/platoon/experiment.xml with `law` on a 0.1 s law link (timeout 1 s),
// the crosscheck detector and `attacks` (an attack file's path; empty: none), on `config`.
std::string PlatoonXml(const std::filesystem::path& attacks, const char* law = kCacc,
                       const std::filesystem::path& config = Platoon() / "platoon.sumocfg") {
  return "<experiment>\n"
         "  <sumo config=\"" + config.string() +
         "\" step-length=\"0.1\" end=\"120\"/>\n"
         "  <controller id=\"cacc\" " + law + " accelMax=\"3\" decelMax=\"9\" speedMax=\"30\" "
         "sensorRange=\"250\" beaconRate=\"10\" beaconLatency=\"0.1\" beaconLoss=\"0\"/>\n"
         "  <acc vehicles=\"p1 p2 p3 p4 p5 p6 p7\" controller=\"cacc\"/>\n"
         "  <profile vehicles=\"p0\" beacons=\"true\" "
         "speed=\"25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)\"/>\n" +
         (attacks.empty() ? std::string() : "  <attacks file=\"" + attacks.string() + "\"/>\n") +
         "  <detector id=\"crosscheck\" type=\"crosscheck\" threshold=\"10\"/>\n"
         "</experiment>\n";
}

// One vehicle's step as the run saw it.
struct Sample {
  double speed = 0.0;
  double accel = 0.0;           // its realised acceleration (what a beacon of it carries)
  double pos = 0.0;             // its front bumper along the lane [m]
  bool active = false;          // its attack was on
  V2vInput fed;                 // what its law was fed
  V2vInput head;                // what its law was fed from its platoon leader
  Observation perceived;        // the radar's measurement as its law read it
  double accel_law = 0.0;       // its law's acceleration
  std::vector<Beacon> arrived;  // what its crosscheck detector read (arrived at this step)
};
using Trace = std::map<std::string, std::vector<Sample>>;

Trace RunTrace(const Experiment& exp, EngineKind kind) {
  Trace trace;
  RunOptions opt;
  opt.on_row = [&](const TrajectoryRow& r, long k) {
    std::vector<Sample>& v = trace[std::string(r.vehicle)];
    ASSERT_EQ(v.size(), static_cast<size_t>(k)) << r.vehicle;
    Sample s;
    s.speed = r.speed;
    s.accel = r.accel;
    s.pos = r.pos;
    if (r.control) {
      s.active = r.control->attack_active;
      s.fed = r.control->v2v_perceived;
      s.head = r.control->platoon_leader;
      s.perceived = r.control->perceived;
      s.accel_law = r.control->accel_law;
      if (const std::vector<Beacon>* b = r.detectors->detectors[0]->BeaconsRead()) s.arrived = *b;
    }
    v.push_back(std::move(s));
  };
  EngineArgs args;
  args.engine = kind;
  const std::unique_ptr<Engine> engine = MakeEngine(exp, args);
  RunSession session(exp, opt, *engine);
  const auto summary = session.Run();
  EXPECT_TRUE(summary["collisions"].empty()) << ToString(kind);
  return trace;
}

Experiment PlatoonWith(const TempDir& dir, const std::string& attack, const char* law = kCacc,
                       const std::filesystem::path& config = Platoon() / "platoon.sumocfg") {
  std::filesystem::path attacks;
  if (!attack.empty()) {
    attacks = dir.path() / "attacks.xml";
    WriteText(attacks, "<attacks>\n  " + attack + "\n</attacks>\n");
  }
  const auto file = dir.path() / "e.xml";
  WriteText(file, PlatoonXml(attacks, law, config));
  return LoadExperiment(file);
}

constexpr EngineKind kEngines[] = {EngineKind::kSumo, EngineKind::kTraci, EngineKind::kOde};

// delay T = 0.5 s: every beacon p4 receives in the window is the one it received T earlier
// without the attack: at step k the newest is p3's speed of step k - 1 - 5, aged 0.6 s. In the
// window's first T nothing arrives (the law holds the last beacon before it, sent at step 398,
// older each step);
// at its end the 5 beacons held back arrive at once with the fresh one. Outside the window p4
// is fed exactly what the attack-free run feeds it.
TEST(MessageAttackRun, DelayShiftsEveryReceivedBeaconByTExactlyOnEveryEngine) {
  TempDir dir("msg-delay");
  const Experiment base = PlatoonWith(dir, "");
  TempDir dir2("msg-delay-attacked");
  const Experiment exp = PlatoonWith(
      dir2, R"(<attack id="d" message="delay" messageDelay="0.5" vehicles="p4" begin="40" end="100"/>)");
  constexpr long kDelaySteps = 5, kOn = 400, kOff = 1000;
  std::map<EngineKind, Trace> traces;
  for (const EngineKind kind : kEngines) {
    const Trace clean = RunTrace(base, kind);
    const Trace t = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = t.at("p4");
    const std::vector<Sample>& p3 = t.at("p3");
    ASSERT_EQ(p4.size(), 1201u);
    long checked = 0;
    for (long k = 0; k < static_cast<long>(p4.size()); ++k) {
      const Sample& s = p4[static_cast<size_t>(k)];
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      ASSERT_EQ(s.active, k >= kOn && k < kOff) << at;
      if (k < kOn) {  // before the window: the attack-free run's beacons
        const Sample& c = clean.at("p4")[static_cast<size_t>(k)];
        ASSERT_EQ(s.fed.received, c.fed.received) << at;
        EXPECT_EQ(s.fed.leader_speed, c.fed.leader_speed) << at;
        EXPECT_EQ(s.fed.age_s, c.fed.age_s) << at;
        continue;
      }
      ASSERT_TRUE(s.fed.received) << at;
      // The sender's step of the newest beacon: delayed by T in the window (the one before the
      // window held through its first T), on time again from the switch-off.
      const long lag = k >= kOff ? kLatencySteps
                                 : std::min(kLatencySteps + kDelaySteps, k - kOn + kLatencySteps + 1);
      EXPECT_EQ(s.fed.leader_speed, p3[static_cast<size_t>(k - lag)].speed) << at;
      EXPECT_NEAR(s.fed.age_s, static_cast<double>(lag) * kDt, 1e-9) << at;
      // What the detector read at this step: one beacon sent `lag` steps ago, none in the
      // window's first T, the held-back ones and the fresh one at the switch-off.
      const size_t n = k == kOff ? kDelaySteps + 1 : (k < kOn + kDelaySteps ? 0 : 1);
      ASSERT_EQ(s.arrived.size(), n) << at;
      if (n > 0) {
        EXPECT_EQ(s.arrived.back().sent_k, k - lag) << at;
        EXPECT_EQ(s.arrived.back().leader_speed_mps, s.fed.leader_speed) << at;
      }
      ++checked;
    }
    EXPECT_EQ(checked, 1201 - kOn);
    // The delayed beacons change p4's driving (the check above is not vacuous).
    double off = 0.0;
    for (size_t k = kOn; k < kOff; ++k) off = std::max(off, std::abs(p4[k].speed - clean.at("p4")[k].speed));
    EXPECT_GT(off, 0.01) << ToString(kind);
    traces[kind] = t;
  }
  // Equal results: TraCI's run is embedded SUMO's; the ODE engine's the same platoon.
  for (const EngineKind kind : {EngineKind::kTraci, EngineKind::kOde}) {
    double worst = 0.0;
    for (const auto& [id, v] : traces.at(EngineKind::kSumo)) {
      const std::vector<Sample>& w = traces.at(kind).at(id);
      ASSERT_EQ(v.size(), w.size()) << id;
      for (size_t k = 0; k < v.size(); ++k) worst = std::max(worst, std::abs(v[k].speed - w[k].speed));
    }
    std::cout << ToString(kind) << " vs sumo: largest speed difference " << std::scientific << worst << " m/s\n";
    EXPECT_LT(worst, 1e-6) << ToString(kind);
  }
}

// A growing delay D(t) = 0.2 + 0.5 tau from 40 s to 60 s: a beacon that reached the radio at
// a arrives at the first step t with t - a >= D(t), in send order (ties at 0.1 s steps: 1e-6).
// By 59.9 s those that reached it at a <= 0.5 t + 19.8 = 49.75 s arrived: 98 of them (a = 40.0
// ... 49.7 s); at the switch-off the rest arrive at once and p4 is fed p3's speed 0.1 s ago.
TEST(MessageAttackRun, GrowingDelayDeliversEachBeaconAtTheFirstStepItsAgeReachesTheDelay) {
  TempDir dir("msg-grow");
  const Experiment exp = PlatoonWith(
      dir, R"(<attack id="d" message="delay" messageDelay="0.2" messageDelayRate="0.5" vehicles="p4" begin="40" end="60"/>)");
  const auto delay = [](double at) { return 0.2 + 0.5 * (at - 40.0); };
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    long last_sent = -1, arrived = 0;
    for (size_t k = 400; k < 600; ++k) {
      const double t = static_cast<double>(k) * kDt;
      for (const Beacon& b : p4[k].arrived) {
        const double a = b.sent_s + kLatencySteps * kDt;  // when the radio delivered it
        const std::string at = "k " + std::to_string(k) + " on " + ToString(kind);
        EXPECT_GE(t - a, delay(t) - 1e-6) << at;
        EXPECT_LT(t - kDt - a, delay(t - kDt) + 1e-6) << at;
        EXPECT_GT(b.sent_k, last_sent) << at;
        last_sent = b.sent_k;
        ++arrived;
      }
    }
    EXPECT_EQ(arrived, 98) << ToString(kind);
    EXPECT_EQ(p4[600].arrived.size(), 600u - 399u - 98u) << ToString(kind);  // sent 497 ... 599
    EXPECT_EQ(p4[600].fed.leader_speed, trace.at("p3")[599].speed) << ToString(kind);
  }
}

// Barrage jamming of p4 from 40 s to 60 s under the expression law: no beacon arrives in the
// window; the law holds the last one (sent at step 398) while it is at most beaconTimeout = 1 s
// old (to step 408), then runs its fallback ks (s - s0 - 1.2 v) + kv dv; from 60 s every beacon
// arrives again, 0.1 s old.
TEST(MessageAttackRun, JamDeliversNoBeaconInTheWindowAndTheLawFallsBackAfterItsTimeout) {
  TempDir dir("msg-jam");
  const Experiment exp = PlatoonWith(
      dir, R"(<attack id="j" message="jam" vehicles="p4" begin="40" end="60"/>)", kExpression);
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    const std::vector<Sample>& p3 = trace.at("p3");
    long fallback = 0;
    for (long k = 400; k < 700; ++k) {
      const Sample& s = p4[static_cast<size_t>(k)];
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      const Observation& o = s.perceived;
      if (k >= 600) {  // delivery resumes
        ASSERT_EQ(s.arrived.size(), 1u) << at;
        EXPECT_EQ(s.arrived[0].sent_k, k - kLatencySteps) << at;
        ASSERT_TRUE(s.fed.received) << at;
        EXPECT_EQ(s.fed.leader_speed, p3[static_cast<size_t>(k - kLatencySteps)].speed) << at;
        continue;
      }
      EXPECT_TRUE(s.arrived.empty()) << at;
      const double age = static_cast<double>(k - 398) * kDt;
      ASSERT_EQ(s.fed.received, age <= 1.0 + 1e-9) << at;
      if (s.fed.received) {
        EXPECT_NEAR(s.fed.age_s, age, 1e-9) << at;
        EXPECT_EQ(s.fed.leader_speed, p3[398].speed) << at;
        EXPECT_NEAR(s.accel_law, 0.8 * s.fed.leader_accel + 0.7 * o.dv + 0.2 * (o.s - 2.5 - 0.6 * o.v), 1e-9) << at;
      } else {
        ++fallback;
        EXPECT_NEAR(s.accel_law, 0.2 * (o.s - 2.5 - 1.2 * o.v) + 0.7 * o.dv, 1e-9) << at;
      }
    }
    EXPECT_EQ(fallback, 600 - 409) << ToString(kind);
  }
}

// messageLoss="0.5": each beacon p4's radio delivers in the window is lost with probability
// 0.5, drawn from the link's key and the beacon's send step, so every engine loses the same
// ones; outside the window none is lost.
TEST(MessageAttackRun, JamWithALossRateLosesTheSameShareOfBeaconsOnEveryEngine) {
  TempDir dir("msg-jam-rate");
  const Experiment exp = PlatoonWith(
      dir, R"(<attack id="j" message="jam" messageLoss="0.5" vehicles="p4" begin="40" end="100"/>)");
  std::map<EngineKind, std::vector<long>> sent;  // the send steps of the beacons that arrived
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    for (size_t k = 1; k < p4.size(); ++k) {
      const bool window = k >= 400 && k < 1000;
      if (!window) {
        EXPECT_EQ(p4[k].arrived.size(), 1u) << "k " << k << " on " << ToString(kind);
        continue;
      }
      for (const Beacon& b : p4[k].arrived) sent[kind].push_back(b.sent_k);
    }
    const double share = static_cast<double>(sent[kind].size()) / 600.0;
    std::cout << ToString(kind) << ": " << sent[kind].size() << " of 600 beacons arrived\n";
    EXPECT_GT(share, 0.4) << ToString(kind);
    EXPECT_LT(share, 0.6) << ToString(kind);
  }
  EXPECT_EQ(sent[EngineKind::kTraci], sent[EngineKind::kSumo]);
  EXPECT_EQ(sent[EngineKind::kOde], sent[EngineKind::kSumo]);
}

// messageFrom="platoonLeader" (reactive jamming of one sender): PATH's p4 keeps its
// predecessor's beacons and loses its platoon leader's (then falls back to Plexe's ACC).
TEST(MessageAttackRun, JamFromOneSenderTakesOnlyThatLink) {
  TempDir dir("msg-jam-from");
  const Experiment exp = PlatoonWith(
      dir, R"(<attack id="j" message="jam" messageFrom="platoonLeader" vehicles="p4" begin="40" end="60"/>)",
      kPath);
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    for (size_t k = 400; k < 600; ++k) {
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      ASSERT_TRUE(p4[k].fed.received) << at;
      EXPECT_NEAR(p4[k].fed.age_s, 0.1, 1e-9) << at;
      EXPECT_EQ(p4[k].head.received, k <= 408) << at;
    }
    EXPECT_TRUE(p4[600].head.received) << ToString(kind);
  }
}

// freeze on p4 from 40 s to 60 s: every beacon p4 receives in the window carries the payload of
// the last one before it (p3's speed and acceleration of step 398, latency 0.1 s) with fresh
// stamps (0.1 s old), so the law never times out; from 60 s p3's own state again.
TEST(MessageAttackRun, FreezeRepeatsTheLastBeaconBeforeTheWindowAtEveryStepAsIfFresh) {
  TempDir dir("msg-freeze");
  const Experiment exp =
      PlatoonWith(dir, R"(<attack id="f" message="freeze" vehicles="p4" begin="40" end="60"/>)");
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    const std::vector<Sample>& p3 = trace.at("p3");
    for (size_t k = 390; k < 700; ++k) {
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      const size_t source = k >= 400 && k < 600 ? 398 : k - 1;
      ASSERT_EQ(p4[k].arrived.size(), 1u) << at;
      EXPECT_EQ(p4[k].arrived[0].sent_k, static_cast<long>(k) - 1) << at;
      EXPECT_EQ(p4[k].arrived[0].leader_speed_mps, p3[source].speed) << at;
      EXPECT_EQ(p4[k].arrived[0].leader_accel_mps2, p3[source].accel) << at;
      ASSERT_TRUE(p4[k].fed.received) << at;
      EXPECT_NEAR(p4[k].fed.age_s, 0.1, 1e-9) << at;
      EXPECT_EQ(p4[k].fed.leader_speed, p3[source].speed) << at;
    }
    EXPECT_GT(std::abs(p3[398].speed - p3[599].speed), 1.5) << "p3 brakes meanwhile";
  }
}

// replay T = 2 s on p4 from 40 s to 100 s: every beacon p4 receives in the window carries p3's
// state 2 s before it was sent (speed and acceleration of step k - 1 - 20), stamped fresh.
TEST(MessageAttackRun, ReplayResendsTheSendersStateTSecondsEarlierAsFresh) {
  TempDir dir("msg-replay");
  const Experiment exp = PlatoonWith(
      dir, R"(<attack id="r" message="replay" messageDelay="2" vehicles="p4" begin="40" end="100"/>)");
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    const std::vector<Sample>& p3 = trace.at("p3");
    for (size_t k = 390; k < 1100; ++k) {
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      const size_t source = k >= 400 && k < 1000 ? k - 1 - 20 : k - 1;
      ASSERT_EQ(p4[k].arrived.size(), 1u) << at;
      EXPECT_EQ(p4[k].arrived[0].sent_k, static_cast<long>(k) - 1) << at;
      EXPECT_EQ(p4[k].arrived[0].leader_speed_mps, p3[source].speed) << at;
      EXPECT_EQ(p4[k].arrived[0].leader_accel_mps2, p3[source].accel) << at;
      EXPECT_EQ(p4[k].fed.leader_speed, p3[source].speed) << at;
      EXPECT_NEAR(p4[k].fed.age_s, 0.1, 1e-9) << at;
    }
  }
}

// Every beacon p4 receives carries p3's position at the send step, in SUMO's x, y frame: on
// the platoon's straight road (lane shape 0,-1.6 -> 8000,-1.6) x is p3's lane position and y
// is -1.6 on every engine, and the three engines' positions are equal.
TEST(BeaconPosition, EveryBeaconCarriesTheSendersPositionAtTheSendStepOnEveryEngine) {
  TempDir dir("beacon-pos");
  const Experiment exp = PlatoonWith(dir, "");
  std::map<EngineKind, std::vector<PlanePoint>> seen;
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    const std::vector<Sample>& p4 = trace.at("p4");
    const std::vector<Sample>& p3 = trace.at("p3");
    for (size_t k = 1; k < p4.size(); ++k) {
      const std::string at = " at k " + std::to_string(k) + " on " + ToString(kind);
      ASSERT_EQ(p4[k].arrived.size(), 1u) << at;
      const Beacon& b = p4[k].arrived[0];
      ASSERT_EQ(b.sent_k, static_cast<long>(k) - 1) << at;
      EXPECT_NEAR(b.pos.x, p3[k - 1].pos, 1e-9) << at;
      EXPECT_NEAR(b.pos.y, -1.6, 1e-12) << at;
      seen[kind].push_back(b.pos);
    }
    EXPECT_GT(seen[kind].back().x - seen[kind].front().x, 1000.0) << "p3 drives on";
  }
  for (const EngineKind kind : {EngineKind::kTraci, EngineKind::kOde}) {
    ASSERT_EQ(seen[kind].size(), seen[EngineKind::kSumo].size());
    for (size_t i = 0; i < seen[kind].size(); ++i) {
      EXPECT_NEAR(seen[kind][i].x, seen[EngineKind::kSumo][i].x, 1e-6) << i << " " << ToString(kind);
      EXPECT_NEAR(seen[kind][i].y, seen[EngineKind::kSumo][i].y, 1e-6) << i << " " << ToString(kind);
    }
  }
}

// The frame is the network's, not the lane's: on a copy of the platoon road whose lane bends
// (shape 100,200 -> 1100,200 -> 5900,6600: 1000 m east, then 8000 m north-east, 9000 m of shape
// for the lane's 8000 m, so SUMO scales lane positions by 9/8), the ODE engine's beacon positions
// equal SUMO's getPosition (embedded and over TraCI), before and after the bend.
TEST(BeaconPosition, TheOdeEngineReproducesSumosPositionOnABentLane) {
  TempDir dir("beacon-bent");
  std::ifstream in(SourceDir() / "scenarios" / "paper" / "paper.net.xml");
  std::string net((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string straight = "shape=\"0.00,-1.60 8000.00,-1.60\"";
  ASSERT_NE(net.find(straight), std::string::npos);
  net.replace(net.find(straight), straight.size(), "shape=\"100.00,200.00 1100.00,200.00 5900.00,6600.00\"");
  WriteText(dir.path() / "bent.net.xml", net);
  WriteText(dir.path() / "bent.sumocfg",
            "<configuration><input><net-file value=\"bent.net.xml\"/><route-files value=\"" +
                (Platoon() / "platoon.rou.xml").string() +
                "\"/></input><time><begin value=\"0\"/><step-length value=\"0.1\"/></time>"
                "<processing><collision.mingap-factor value=\"0\"/><collision.action "
                "value=\"warn\"/></processing></configuration>\n");
  const Experiment exp = PlatoonWith(dir, "", kCacc, dir.path() / "bent.sumocfg");
  std::map<EngineKind, std::vector<PlanePoint>> seen;
  for (const EngineKind kind : kEngines) {
    const Trace trace = RunTrace(exp, kind);
    for (size_t k = 1; k < trace.at("p4").size(); ++k) {
      ASSERT_EQ(trace.at("p4")[k].arrived.size(), 1u) << k << " " << ToString(kind);
      seen[kind].push_back(trace.at("p4")[k].arrived[0].pos);
    }
  }
  const std::vector<PlanePoint>& sumo = seen[EngineKind::kSumo];
  // p3 departs at 723.5 m (813.9 m of shape: on the first segment, y = 200) and is past the
  // bend (889 m of lane) at the end.
  EXPECT_NEAR(sumo.front().y, 200.0, 1e-9);
  EXPECT_GT(sumo.back().y, 1000.0);
  for (const EngineKind kind : {EngineKind::kTraci, EngineKind::kOde}) {
    ASSERT_EQ(seen[kind].size(), sumo.size());
    double worst = 0.0;
    for (size_t i = 0; i < sumo.size(); ++i) {
      worst = std::max({worst, std::abs(seen[kind][i].x - sumo[i].x), std::abs(seen[kind][i].y - sumo[i].y)});
    }
    std::cout << ToString(kind) << " vs sumo on the bent lane: largest position difference "
              << std::scientific << worst << " m\n";
    EXPECT_LT(worst, 1e-6) << ToString(kind);
  }
}

// A reader of a link gets the receiver's own position with the beacons (ReceivedBeacons::
// receiver_pos), on an observer link and on a law link of each topology, beside the beacon's
// sender position (the session fills Heard from the engine's x, y: the runs above).
TEST(BeaconPosition, EveryLinkGivesItsReadersTheReceiversOwnPosition) {
  V2vChannel ch;
  ch.Open(0);
  LinkSpec observer;
  observer.kind = LinkSpec::Kind::kObserver;
  const int o = ch.AddLink(0, observer);
  V2vLinkParams p;
  p.latency_s = 0.0;
  const int law = ch.AddLawLink(0, p, 1);
  const int head = ch.AddLawLink(0, p, 2, {}, LinkTopology::kPlatoonLeader);
  ASSERT_EQ(ch.SenderSlot(0, 1, 11), 1);
  ASSERT_EQ(ch.SenderSlot(0, 2, 12, LinkTopology::kPlatoonLeader), 2);
  Heard ahead;
  ahead.sender = 1;
  ahead.in_range = ahead.cooperative = true;
  ahead.speed_mps = 20.0;
  ahead.pos = {120.0, -1.6};
  ahead.own_speed_mps = 19.0;
  ahead.own_pos = {100.0, -1.6};
  Heard leader = ahead;
  leader.sender = 2;
  leader.pos = {160.0, -1.6};
  ch.Step(0, 0, 0.0, 0.1, ahead, &leader);
  for (const int link : {o, law, head}) {
    const ReceivedBeacons& rx = ch.Received(0)[static_cast<size_t>(link)];
    EXPECT_EQ(rx.receiver_pos.x, 100.0) << link;
    EXPECT_EQ(rx.receiver_pos.y, -1.6) << link;
    ASSERT_EQ(rx.arrived.size(), 1u) << link;
    EXPECT_EQ(rx.arrived[0].pos.x, link == head ? 160.0 : 120.0) << link;
    EXPECT_EQ(rx.arrived[0].pos.y, -1.6) << link;
  }
  // Without a platoon leader (none heard) its link still reports where the receiver is.
  ch.Step(0, 1, 0.1, 0.1, ahead);
  EXPECT_EQ(ch.Received(0)[static_cast<size_t>(head)].receiver_pos.x, 100.0);
}

// Each refusal names the file and line, the value and what was expected.
TEST(MessageAttackLoad, RefusesBadMessageAttributesWithFileAndLine) {
  TempDir dir("msg-load");
  const auto file = dir.path() / "a.xml";
  const auto refused = [&](const std::string& attack, const std::string& expected) {
    WriteText(file, "<attacks>\n  " + attack + "\n</attacks>\n");
    try {
      (void)LoadAttacks(file);
      ADD_FAILURE() << "accepted: " << attack;
    } catch (const InvalidInput& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("a.xml:2"), std::string::npos) << m;
      EXPECT_NE(m.find(expected), std::string::npos) << m;
    }
  };
  const std::string head = R"(<attack id="d" vehicles="p4" begin="40" end="100" )";
  refused(head + R"(message="delay"/>)", "message=\"delay\" needs messageDelay");
  refused(head + R"(message="stall" messageDelay="1"/>)", "message=\"stall\": expected delay, jam, freeze or replay");
  refused(head + R"(message="replay"/>)", "message=\"replay\" needs messageDelay");
  refused(head + R"(message="replay" messageDelay="0"/>)", "messageDelay");
  refused(head + R"(message="freeze" messageLoss="1"/>)", "messageLoss is for message=\"jam\" only");
  refused(head + R"(message="jam" messageLoss="0"/>)", "messageLoss=0: expected a probability in (0, 1]");
  refused(head + R"(message="jam" messageLoss="1.5"/>)", "expected a probability in (0, 1]");
  refused(head + R"(message="jam" messageDelay="1"/>)", "messageDelay is for message=\"delay\" or \"replay\" only");
  refused(head + R"(message="delay" messageDelay="1" messageLoss="0.5"/>)", "messageLoss is for message=\"jam\" only");
  refused(head + R"(messageDelay="1" leaderSpeed="2" type="additive"/>)", "messageDelay needs message=");
  refused(head + R"(message="delay" messageDelay="-1"/>)", "messageDelay");
  refused(head + R"(message="delay" messageDelay="0.5" messageDelayRate="1"/>)", "expected a rate in [0, 1)");
  refused(head + R"(message="delay" messageDelay="0"/>)", "delays nothing");
  refused(head + R"(message="delay" messageDelay="0.5" messageFrom="p3"/>)",
          "messageFrom=\"p3\": expected predecessor or platoonLeader");
  refused(head + R"(message="delay" messageDelay="0.5" rampIn="2"/>)", "a message attack is on or off");
  refused(head + R"(message="delay" messageDelay="0.5" messageJitter="1"/>)", "messageJitter");
  // A message attack alone needs no type; with a value function it does (as ever).
  WriteText(file, "<attacks>\n  " + head + R"(message="delay" messageDelay="0.5"/>)" + "\n</attacks>\n");
  const AttackSet set = LoadAttacks(file);
  ASSERT_TRUE(set.attacks[0]->message());
  EXPECT_EQ(set.attacks[0]->Describe(), "message = delay 0.5 s");
  refused(head + R"(message="delay" messageDelay="0.5" leaderSpeed="2"/>)", "type");
  WriteText(file, "<attacks>\n  " + head + R"(message="jam" messageLoss="0.25" messageFrom="predecessor"/>)" + "\n</attacks>\n");
  EXPECT_EQ(LoadAttacks(file).attacks[0]->Describe(), "message = jam 0.25 from predecessor");
}

}  // namespace
}  // namespace accattack
