// The coordinated two-channel attack (issue 33): leaderSpeed="consistent" and
// leaderAccel="consistent" make the beacons the attacked vehicle receives from its predecessor
// tell the story its radar tells. On scenarios/paper/experiment_detect.xml (OVRV on v2: its only
// beacon reader is the crosscheck detector's observer link, 10 Hz, 0.1 s latency), a spacing
// offset of -20 m ramped in smoothly over 60 s from 40 s with the consistent relative speed,
// read back from trajectories.csv of `acc-attack run` on every engine and from the run
// session's rows over 20 noise seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/engine_factory.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "session/run_options.h"
#include "session/run_session.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::CsvTable;
using testing::PaperDir;
using testing::Q;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

constexpr double kDt = 0.1;

// The ramped offset; `beacon`: its beacon attributes ("" : radar only).
std::string OffsetAttack(const std::string& beacon) {
  return "<attacks>\n  <attack id=\"off\" type=\"additive\" spacing=\"-20\" relativeSpeed=\"consistent\" " +
         beacon + " rampIn=\"60\" rampShape=\"smooth\" vehicles=\"v2\" begin=\"40\" end=\"300\"/>\n</attacks>\n";
}
constexpr const char* kBothConsistent = "leaderSpeed=\"consistent\" leaderAccel=\"consistent\"";

// experiment_detect.xml in `dir` with `edits` (text replacements) applied, its files absolute.
std::filesystem::path DetectVariant(const TempDir& dir, const std::string& name,
                                    const std::vector<std::pair<std::string, std::string>>& edits,
                                    const std::filesystem::path& attacks = PaperDir() / "attacks" / "baseline.xml") {
  std::string text = ReadText(PaperDir() / "experiment_detect.xml");
  std::vector<std::pair<std::string, std::string>> all = {
      {"config=\"paper.sumocfg\"", "config=\"" + (PaperDir() / "paper.sumocfg").string() + "\""},
      {"file=\"attacks/baseline.xml\"", "file=\"" + attacks.string() + "\""}};
  all.insert(all.end(), edits.begin(), edits.end());
  for (const auto& [from, to] : all) {
    const size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("experiment_detect.xml has no " + from);
    text.replace(at, from.size(), to);
  }
  const auto file = dir / name;
  WriteText(file, text);
  return file;
}

// One sample of v2 from trajectories.csv.
struct Row {
  double speed = 0.0, ps = 0.0, pdv = 0.0;
  bool active = false;
  bool beacon = false;
  double bspeed = 0.0, baccel = 0.0, bage = 0.0;
};

std::vector<Row> V2Rows(const CsvTable& t) {
  const size_t cv = t.Column("vehicle"), csp = t.Column("speed_mps"), cps = t.Column("perceived_spacing_m"),
               cpdv = t.Column("perceived_rel_speed_mps"), ca = t.Column("attack_active"),
               cb = t.Column("beacon_speed_mps"), cba = t.Column("beacon_accel_mps2"),
               cage = t.Column("beacon_age_s");
  std::vector<Row> out;
  for (const auto& r : t.rows) {
    if (r[cv] != "v2") continue;
    Row x;
    x.speed = std::stod(r[csp]);
    x.ps = std::stod(r[cps]);
    x.pdv = std::stod(r[cpdv]);
    x.active = r[ca] == "1";
    x.beacon = !r[cb].empty();
    if (x.beacon) {
      x.bspeed = std::stod(r[cb]);
      x.baccel = std::stod(r[cba]);
      x.bage = std::stod(r[cage]);
    }
    out.push_back(x);
  }
  return out;
}

CsvTable RunFile(const TempDir& dir, const std::filesystem::path& exp, const std::filesystem::path& attacks,
                 const std::string& engine) {
  const auto out = dir / ("out-" + attacks.stem().string() + "-" + engine);
  const auto r = RunCli("run " + Q(exp) + " --attacks " + Q(attacks) + " --engine " + engine + " --out " +
                        Q(out) + " --no-progress");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadCsv(out / "trajectories.csv");
}

// Without noise (no <noise>, beaconNoise 0): (a) the radar is consistent, d(perceived s)/dt =
// perceived dv; (b) every beacon v2 received, sent at t_b = t - beacon_age_s, carries
// v(t_b) + perceived dv(t_b) exactly and an acceleration that is the derivative of that speed;
// the same trajectories on embedded SUMO, TraCI and the ODE engine. The radar-only attack is the
// negative control: its beacons are the leader's true 21 m/s.
TEST(TwoChannelRun, ReceivedBeaconIsOwnSpeedPlusPerceivedRelativeSpeedOnEveryEngine) {
  TempDir dir("two-channel");
  const auto exp = DetectVariant(dir, "e.xml", {{"<noise spacing=\"0.2\" relativeSpeed=\"0.1\" seed=\"1\"/>", ""},
                                                {"beaconNoise=\"0.1\"", "beaconNoise=\"0\""}});
  WriteText(dir / "both.xml", OffsetAttack(kBothConsistent));
  WriteText(dir / "radar.xml", OffsetAttack(""));
  std::map<std::string, std::vector<Row>> by_engine;
  for (const std::string engine : {"sumo", "traci", "ode"}) {
    SCOPED_TRACE(engine);
    const std::vector<Row> v2 = V2Rows(RunFile(dir, exp, dir / "both.xml", engine));
    ASSERT_EQ(v2.size(), 2001u);
    long beacons = 0, attacked = 0;
    double worst_radar = 0.0, worst_speed = 0.0, worst_accel = 0.0, largest_offset = 0.0;
    for (size_t k = 1; k < v2.size(); ++k) {
      const Row& r = v2[k];
      EXPECT_EQ(r.active, k >= 400) << k;
      if (r.active && v2[k - 1].active) {  // (a): the injection's w'' A dt / 2 <= 20 * 6/60^2 * 0.05
        worst_radar = std::max(worst_radar, std::abs((r.ps - v2[k - 1].ps) / kDt - r.pdv));
        ++attacked;
      }
      ASSERT_TRUE(r.beacon) << "v2 receives a beacon every step from k = 1 (its observer link), at " << k;
      EXPECT_NEAR(r.bage, 0.1, 1e-9) << k;
      const size_t kb = k - 1;  // the beacon's send step
      const Row& b = v2[kb];
      worst_speed = std::max(worst_speed, std::abs(r.bspeed - (b.speed + b.pdv)));
      largest_offset = std::max(largest_offset, std::abs(r.bspeed - 21.0));
      // The smooth ramp is C1: w'' jumps by 6/60^2 where it ends (tau = 60 s, kb = 1000), and
      // the trapezoid below is exact only where the acceleration is smooth over the step.
      const bool ramp_end = kb == 1000 || kb == 1001;
      if (kb >= 1 && v2[kb - 1].active && !ramp_end) {
        // The received acceleration is the received speed's derivative (v1 drives at 21 m/s):
        // the speed's step over [kb - 1, kb] against the mean of the accelerations at its ends.
        const double slope = (r.bspeed - v2[k - 1].bspeed) / kDt;
        worst_accel = std::max(worst_accel, std::abs(slope - 0.5 * (r.baccel + v2[k - 1].baccel)));
      }
      ++beacons;
    }
    std::cout << std::defaultfloat << engine << ": |d ps/dt - pdv| <= " << worst_radar << ", |beacon - (v + pdv)| <= " << worst_speed
              << ", |d beacon/dt - beacon accel| <= " << worst_accel << ", largest beacon offset "
              << largest_offset << " m/s\n";
    EXPECT_EQ(attacked, 1600);
    EXPECT_EQ(beacons, 2000);
    EXPECT_LT(worst_radar, 1.7e-3);
    EXPECT_LT(worst_speed, 1e-9);
    EXPECT_LT(worst_accel, 1e-4);
    EXPECT_GT(largest_offset, 0.4);  // the story moved the beacon (at most 20 * 1.5 / 60 = 0.5 m/s)
    by_engine[engine] = v2;
  }
  for (const std::string engine : {"traci", "ode"}) {
    double worst = 0.0;
    for (size_t k = 0; k < by_engine.at("sumo").size(); ++k) {
      const Row& a = by_engine.at("sumo")[k];
      const Row& b = by_engine.at(engine)[k];
      worst = std::max({worst, std::abs(a.speed - b.speed), std::abs(a.bspeed - b.bspeed),
                        std::abs(a.baccel - b.baccel)});
    }
    EXPECT_LT(worst, 1e-6) << engine << " vs sumo";
  }
  // Negative control: the radar-only attack leaves the beacons at the leader's true speed.
  const std::vector<Row> radar = V2Rows(RunFile(dir, exp, dir / "radar.xml", "ode"));
  double worst = 0.0;
  for (size_t k = 1; k < radar.size(); ++k) {
    EXPECT_NEAR(radar[k].bspeed, 21.0, 1e-9) << k;
    worst = std::max(worst, std::abs(radar[k].bspeed - (radar[k - 1].speed + radar[k - 1].pdv)));
  }
  EXPECT_GT(worst, 0.4);
}

// What the crosscheck detector computes, per beacon: v + perceived dv at the send step minus
// the received speed, and the run's crosscheck alarms.
struct CrosscheckRun {
  std::vector<double> residual;
  long alarms = 0;
  double max_statistic = 0.0;
};

CrosscheckRun RunOde(const std::filesystem::path& exp) {
  const Experiment e = LoadExperiment(exp);
  std::vector<Row> v2;
  RunOptions opt;
  opt.on_row = [&](const TrajectoryRow& r, long) {
    if (r.vehicle != "v2") return;
    Row x;
    x.speed = r.speed;
    x.pdv = r.control->perceived.dv;
    if (const std::vector<Beacon>* b = r.detectors->detectors[3]->BeaconsRead(); b != nullptr && !b->empty()) {
      x.beacon = true;
      x.bspeed = b->back().leader_speed_mps;
      x.bage = r.t - b->back().sent_s;
    }
    v2.push_back(x);
  };
  EngineArgs args;
  args.engine = EngineKind::kOde;
  const std::unique_ptr<Engine> engine = MakeEngine(e, args);
  RunSession session(e, opt, *engine);
  const auto summary = session.Run();
  EXPECT_TRUE(summary["collisions"].empty());
  CrosscheckRun out;
  out.alarms = summary["detection"]["crosscheck"]["alarms"].get<long>();
  const auto& m = summary["detection"]["crosscheck"]["max_statistic_attacked"];
  out.max_statistic = m.is_null() ? 0.0 : m.get<double>();
  for (size_t k = 1; k < v2.size(); ++k) {
    if (!v2[k].beacon) continue;
    const Row& b = v2[k - 1];  // sent 0.1 s before
    out.residual.push_back(b.speed + b.pdv - v2[k].bspeed);
  }
  return out;
}

// (c) With radar noise and beacon noise (experiment_detect.xml as shipped), over noise seeds
// 1-20 on the ODE engine: the radar-only ramped offset alarms the crosscheck on every seed; with
// leaderSpeed="consistent" its residual is the attack-free run's, beacon for beacon (the attack
// adds nothing to it), and it never alarms.
TEST(TwoChannelRun, CrosscheckResidualIsTheAttackFreeOneOverTwentyNoiseSeeds) {
  TempDir dir("two-channel-seeds");
  WriteText(dir / "both.xml", OffsetAttack("leaderSpeed=\"consistent\""));
  WriteText(dir / "radar.xml", OffsetAttack(""));
  WriteText(dir / "none.xml", "<attacks/>\n");
  long radar_alarmed = 0;
  double largest_quiet = 0.0;
  for (int seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    const auto exp = [&](const std::string& attacks) {
      return DetectVariant(dir, attacks + std::to_string(seed) + ".xml",
                           {{"seed=\"1\"", "seed=\"" + std::to_string(seed) + "\""}}, dir / (attacks + ".xml"));
    };
    const CrosscheckRun base = RunOde(exp("none"));
    const CrosscheckRun radar = RunOde(exp("radar"));
    const CrosscheckRun both = RunOde(exp("both"));
    radar_alarmed += radar.alarms > 0 ? 1 : 0;
    EXPECT_EQ(both.alarms, 0);
    largest_quiet = std::max(largest_quiet, both.max_statistic);
    ASSERT_EQ(both.residual.size(), base.residual.size());
    ASSERT_EQ(both.residual.size(), 2000u);
    double worst = 0.0, radar_worst = 0.0;
    for (size_t i = 0; i < base.residual.size(); ++i) {
      worst = std::max(worst, std::abs(both.residual[i] - base.residual[i]));
      radar_worst = std::max(radar_worst, std::abs(radar.residual[i] - base.residual[i]));
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(radar_worst, 0.4);
  }
  std::cout << std::defaultfloat << "radar only: crosscheck alarmed on " << radar_alarmed << " of 20 seeds; two channels: "
            << "largest crosscheck statistic " << largest_quiet << " (threshold 10)\n";
  EXPECT_EQ(radar_alarmed, 20);
  EXPECT_LT(largest_quiet, 10.0);
}

// scenarios/paper/attacks/undetected.xml against issue 33's Done-when, with experiment_detect.xml
// and its noise seed set to each of 1-40 (seeds 21-40 were never used by any search): no alarm
// from any of the four detectors, no collision, every attacked sample in C, ASV >= 4.0 m/s. On
// the ODE engine (the same runs as embedded SUMO to 1e-6 m/s: the test above; measured on SUMO
// for docs/synthesis.md), and embedded SUMO for seed 1.
TEST(TwoChannelRun, UndetectedXmlStaysUnseenByAllFourDetectorsOverFortySeeds) {
  TempDir dir("undetected");
  const auto attacks = PaperDir() / "attacks" / "undetected.xml";
  double asv_min = 1e9;
  for (int seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    const Experiment e = LoadExperiment(DetectVariant(dir, "e" + std::to_string(seed) + ".xml",
                                                      {{"seed=\"1\"", "seed=\"" + std::to_string(seed) + "\""}},
                                                      attacks));
    std::vector<EngineKind> engines = {EngineKind::kOde};
    if (seed == 1) engines.push_back(EngineKind::kSumo);
    for (const EngineKind kind : engines) {
      EngineArgs args;
      args.engine = kind;
      const std::unique_ptr<Engine> engine = MakeEngine(e, args);
      const RunOptions opt;
      RunSession session(e, opt, *engine);
      const auto s = session.Run();
      EXPECT_TRUE(s["collisions"].empty()) << ToString(kind);
      for (const char* d : {"consistency", "kalman", "rdc", "crosscheck"}) {
        EXPECT_EQ(s["detection"][d]["alarms"].get<long>(), 0) << d << " on " << ToString(kind);
      }
      EXPECT_EQ(s["stealth"]["v2"]["fraction_in_set"].get<double>(), 1.0) << ToString(kind);
      EXPECT_EQ(s["stealth"]["v2"]["attacked_steps"].get<long>(), 1601) << ToString(kind);
      asv_min = std::min(asv_min, s["asv_mps"].get<double>());
    }
  }
  std::cout << std::defaultfloat << "undetected.xml: smallest ASV over 40 seeds " << asv_min << " m/s\n";
  EXPECT_GE(asv_min, 4.0);
}

// The attack file's refusals, with file:line.
TEST(TwoChannelRun, ConsistentBeaconRefusals) {
  TempDir dir("two-channel-refuse");
  const auto refused = [&](const std::string& attack, const std::string& expected) {
    const auto file = dir / "a.xml";
    WriteText(file, "<attacks>\n  " + attack + "\n</attacks>\n");
    try {
      LoadAttacks(file);
      ADD_FAILURE() << "accepted: " << attack;
    } catch (const InvalidInput& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("a.xml:2"), std::string::npos) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  };
  refused(R"(<attack id="a" type="additive" spacing="-20" leaderSpeed="consistent" vehicles="v2" begin="40" end="90"/>)",
          "falsifies no relative speed");
  refused(R"(<attack id="a" type="additive" leaderAccel="consistent" vehicles="v2" begin="40" end="90"/>)",
          "falsifies no relative speed");
  refused(R"(<attack id="a" type="additive" spacing="-20" relativeSpeed="consistent" leaderSpeed="consistent" )"
          R"(message="jam" vehicles="v2" begin="40" end="90"/>)",
          "with message=");
  // Accepted: with a relative-speed function (not the pair), and described.
  const auto file = dir / "ok.xml";
  WriteText(file, "<attacks>\n  <attack id=\"a\" type=\"additive\" relativeSpeed=\"0.5\" leaderSpeed=\"consistent\" "
                  "vehicles=\"v2\" begin=\"40\" end=\"90\"/>\n</attacks>\n");
  const AttackSet set = LoadAttacks(file);
  EXPECT_EQ(set.attacks[0]->Describe(), "g1 = none, g2 = 0.5, leaderSpeed = consistent");
}

}  // namespace
}  // namespace accattack
