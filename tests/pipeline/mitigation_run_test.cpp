// Mitigation (issue 22) on real SUMO: Cases 5 and 6 no longer collide with the rdc or the
// cross-check detector and the takeover or fusion fallback; embedded SUMO, TraCI and the ODE
// engine's euler drive the same mitigated string; the attack-free baseline with noise and the
// detection thresholds switches nobody; summary.json and the fallback column agree; runs
// without <mitigation> are unchanged; the integrators that cannot take it refuse it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/ode/ode_engine.h"
#include "io/experiment.h"
#include "session/run_options.h"
#include "session/run_session.h"
#include "sumo_test_util.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::Q;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;
using Json = nlohmann::ordered_json;

std::filesystem::path MitigateExperiment() { return PaperDir() / "experiment_mitigate.xml"; }
std::filesystem::path Case(const std::string& name) { return PaperDir() / "attacks" / (name + ".xml"); }

// experiment_mitigate.xml with `attack`, the mitigation on `detectors` with `action`.
Experiment Mitigated(const std::string& attack, const std::vector<std::string>& detectors,
                     FallbackKind action) {
  Experiment exp = LoadExperiment(MitigateExperiment(), Case(attack));
  MitigationSpec& m = *exp.mitigation;
  m.detectors = detectors;
  m.detector_index.clear();
  for (const auto& id : detectors) {
    for (size_t i = 0; i < exp.detectors.size(); ++i) {
      if (exp.detectors[i].id == id) m.detector_index.push_back(i);
    }
  }
  EXPECT_EQ(m.detector_index.size(), detectors.size());
  SetMitigationAction(exp, action);
  return exp;
}

// One recorded sample of a run kept in memory.
struct Sample {
  double t;
  std::string vehicle;
  double speed, pos;
  int fallback;  // -1: no decision stage on this row
};
struct Recorded {
  Json summary;
  std::vector<Sample> rows;
};

Recorded RunOn(const Experiment& exp, const std::string& engine) {
  Recorded run;
  RunOptions opt;  // in memory
  opt.on_row = [&](const TrajectoryRow& r, long) {
    run.rows.push_back({r.t, std::string(r.vehicle), r.speed, r.pos,
                        r.mitigation ? static_cast<int>(r.mitigation->fallback) : -1});
  };
  if (engine == "ode") {
    OdeEngine ode(exp, OdeOptions{});  // euler: SUMO's update
    RunSession s(exp, opt, ode);
    run.summary = s.Run();
    return run;
  }
  auto sumo = engine == "traci" ? MakeTraciSumo() : MakeEmbeddedSumo();
  run.summary = testing::RunOnSumo(exp, *sumo, opt);
  return run;
}

TEST(MitigationRun, Cases5And6DoNotCollideWithRdcOrCrosscheckAndTakeoverOrFusion) {
  for (const std::string c : {"case5", "case6"}) {
    // Without the mitigation: v2 hits v1 at 59.6 s (seed Cases 5 and 6).
    Experiment none = LoadExperiment(MitigateExperiment(), Case(c));
    none.mitigation.reset();
    const Recorded before = RunOn(none, "sumo");
    ASSERT_FALSE(before.summary["collisions"].empty()) << c;
    EXPECT_DOUBLE_EQ(before.summary["collisions"][0]["time"].get<double>(), 59.6) << c;
    EXPECT_EQ(before.summary["collisions"][0]["collider"], "v2");
    for (const std::string d : {"rdc", "crosscheck"}) {
      for (const FallbackKind action : {FallbackKind::kTakeover, FallbackKind::kFusion}) {
        const Recorded r = RunOn(Mitigated(c, {d}, action), "sumo");
        const Json& m = r.summary["mitigation"];
        SCOPED_TRACE(c + " " + d + " " + ToString(action));
        EXPECT_TRUE(r.summary["collisions"].empty()) << r.summary["collisions"].dump();
        EXPECT_EQ(m["vehicles_switched"], 1);
        EXPECT_EQ(m["false_switches"], 0);
        EXPECT_GE(m["first_switch_s"].get<double>(), 50.0);
        EXPECT_LE(m["first_switch_s"].get<double>(), 50.5);
        EXPECT_GT(r.summary["speed_min_mps"]["v2"].get<double>(), 15.0) << "no emergency stop";
        if (action == FallbackKind::kFusion) {
          EXPECT_EQ(m["fusion"]["steps_beyond_bound"], 0);
          EXPECT_LT(m["fusion"]["max_error_m"].get<double>(), m["fusion"]["max_bound_m"].get<double>());
        }
      }
    }
    // A larger gap alone does not help against an 11-fold spacing (Case 5): it still collides.
    const Recorded wide = RunOn(Mitigated(c, {"crosscheck"}, FallbackKind::kConservative), "sumo");
    EXPECT_FALSE(wide.summary["collisions"].empty()) << c;
  }
}

TEST(MitigationRun, EmbeddedTraciAndOdeEulerDriveTheSameMitigatedString) {
  struct Combo {
    std::string attack;
    FallbackKind action;
  };
  std::vector<Combo> combos;
  for (const std::string c : {"baseline", "case1", "case2", "case3", "case4", "case5", "case6"}) {
    combos.push_back({c, FallbackKind::kFusion});
  }
  combos.push_back({"case3", FallbackKind::kTakeover});
  for (const FallbackKind a : {FallbackKind::kTakeover, FallbackKind::kConservative, FallbackKind::kBrake}) {
    combos.push_back({"case5", a});
  }
  for (const Combo& combo : combos) {
    SCOPED_TRACE(combo.attack + " " + ToString(combo.action));
    const Experiment exp = Mitigated(combo.attack, {"crosscheck"}, combo.action);
    const Recorded sumo = RunOn(exp, "sumo"), traci = RunOn(exp, "traci"), ode = RunOn(exp, "ode");
    EXPECT_EQ(sumo.summary["mitigation"], traci.summary["mitigation"]);
    EXPECT_EQ(sumo.summary["mitigation"], ode.summary["mitigation"]);
    // (Not TraCI's collisions: libtraci 1.15 does not implement Simulation::getCollisions,
    // eclipse-sumo/sumo#12861, so a TraCI run reports none; its speeds are compared below.)
    EXPECT_EQ(sumo.summary["collisions"], ode.summary["collisions"]);
    ASSERT_EQ(sumo.rows.size(), traci.rows.size());
    ASSERT_EQ(sumo.rows.size(), ode.rows.size());
    double worst = 0.0;
    long fallback_rows = 0;
    for (size_t i = 0; i < sumo.rows.size(); ++i) {
      const Sample &a = sumo.rows[i], &b = traci.rows[i], &c = ode.rows[i];
      ASSERT_EQ(a.vehicle, b.vehicle);
      ASSERT_EQ(a.vehicle, c.vehicle);
      ASSERT_EQ(a.speed, b.speed) << "embedded = TraCI, bit for bit: " << a.vehicle << " t " << a.t;
      ASSERT_EQ(a.fallback, b.fallback);
      ASSERT_EQ(a.fallback, c.fallback) << a.vehicle << " t " << a.t;
      worst = std::max(worst, std::abs(a.speed - c.speed));
      fallback_rows += a.fallback == 1;
    }
    EXPECT_LT(worst, 1e-9) << "largest speed difference, SUMO vs ODE euler";
    if (combo.attack == "baseline" || combo.attack == "case1") {
      EXPECT_EQ(fallback_rows, 0);
    } else {
      EXPECT_GT(fallback_rows, 0) << "the crosscheck catches Cases 2-6";
    }
  }
}

TEST(MitigationRun, BaselineWithNoiseAndTheDetectionThresholdsSwitchesNobodyOverTenSeeds) {
  for (long seed = 1; seed <= 10; ++seed) {
    // Any of the four detectors of experiment_detect.xml switches the vehicle.
    Experiment exp = Mitigated("baseline", {"consistency", "kalman", "rdc", "crosscheck"},
                               FallbackKind::kBrake);
    exp.noise.seed = seed;
    const Recorded r = RunOn(exp, "sumo");
    const Json& m = r.summary["mitigation"];
    EXPECT_EQ(m["switches"], 0) << "seed " << seed;
    EXPECT_EQ(m["vehicles_switched"], 0) << "seed " << seed;
    EXPECT_EQ(m["time_in_fallback_s"].get<double>(), 0.0);
    for (const Sample& s : r.rows) {
      if (s.vehicle == "v2") {
        ASSERT_EQ(s.fallback, 0) << "seed " << seed << " t " << s.t;
      }
    }
  }
}

TEST(MitigationRun, SummaryAndFallbackColumnAgreeAndRunsWithoutItAreUnchanged) {
  TempDir dir("mitigation-cli");
  auto r = RunCli("run " + Q(MitigateExperiment()) + " --attacks " + Q(Case("case5")) + " --out " +
                  Q(dir / "run") + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json s = Json::parse(ReadText(dir / "run" / "summary.json"));
  const Json& m = s["mitigation"];
  EXPECT_EQ(m["action"], "fusion");
  EXPECT_EQ(m["detectors"], Json::array({"crosscheck"}));
  const auto t = ReadCsv(dir / "run" / "trajectories.csv");
  EXPECT_EQ(t.header.back(), "fallback");
  const size_t fb = t.Column("fallback");
  long ones = 0, onsets = 0, backs = 0;
  double first = NAN;
  std::string last = "0";
  for (const auto& row : t.rows) {
    if (row[t.Column("vehicle")] != "v2") {
      EXPECT_EQ(row[fb], "") << "a human has no decision stage";
      continue;
    }
    ASSERT_TRUE(row[fb] == "0" || row[fb] == "1") << row[fb];
    if (row[fb] == "1" && last == "0") {
      ++onsets;
      if (std::isnan(first)) first = std::stod(row[t.Column("time")]);
      EXPECT_EQ(row[t.Column("alarm_crosscheck")], "1") << "a switch needs an alarm";
    }
    if (row[fb] == "0" && last == "1") {
      ++backs;
      EXPECT_EQ(row[t.Column("alarm_crosscheck")], "0") << "never back during an alarm";
    }
    ones += row[fb] == "1";
    last = row[fb];
  }
  EXPECT_EQ(onsets, m["switches"].get<long>());
  EXPECT_EQ(backs, m["switches_back"].get<long>());
  EXPECT_NEAR(first, m["first_switch_s"].get<double>(), 1e-9);
  EXPECT_NEAR(0.1 * static_cast<double>(ones), m["time_in_fallback_s"].get<double>(), 1e-6);
  EXPECT_EQ(m["vehicles"]["v2"]["switches"], m["switches"]);
  // The same case with the detection experiment: no mitigation key, no fallback column.
  r = RunCli("run " + Q(PaperDir() / "experiment_detect.xml") + " --attacks " + Q(Case("case5")) +
             " --out " + Q(dir / "plain") + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(Json::parse(ReadText(dir / "plain" / "summary.json")).contains("mitigation"));
  EXPECT_EQ(ReadCsv(dir / "plain" / "trajectories.csv").header.back(), "alarm_crosscheck");
  // Unchanged: until the first switch the mitigated run is the plain one, row for row and
  // column for column (the fallback column aside); after it they differ.
  const auto plain = ReadCsv(dir / "plain" / "trajectories.csv");
  ASSERT_EQ(plain.header.size() + 1, t.header.size());
  size_t before = 0, unequal_before = 0;
  bool differs_after = false;
  for (size_t i = 0; i < t.rows.size() && i < plain.rows.size(); ++i) {
    std::vector<std::string> row(t.rows[i].begin(), t.rows[i].end() - 1);  // without fallback
    if (std::stod(t.rows[i][t.Column("time")]) < first - 1e-9) {
      if (row != plain.rows[i] && unequal_before++ == 0) ADD_FAILURE() << "first unequal row " << i;
      ++before;
    } else {
      differs_after = differs_after || row != plain.rows[i];
    }
  }
  EXPECT_EQ(unequal_before, 0u);
  EXPECT_EQ(before, static_cast<size_t>(std::lround(first / 0.1)) * 10u) << "10 vehicles per sample";
  EXPECT_TRUE(differs_after) << "the fallback changed nothing";
  // An attack-free run that never switches is the plain run in every row: the decision stage
  // of a vehicle not in fallback passes the perceived measurement through unchanged.
  for (const auto& [name, experiment] : {std::pair<std::string, std::filesystem::path>{"quiet", MitigateExperiment()},
                                         {"quiet-plain", PaperDir() / "experiment_detect.xml"}}) {
    r = RunCli("run " + Q(experiment) + " --attacks " + Q(Case("baseline")) + " --out " + Q(dir / name) +
               " --no-progress");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_EQ(Json::parse(ReadText(dir / "quiet" / "summary.json"))["mitigation"]["switches"], 0);
  const auto quiet = ReadCsv(dir / "quiet" / "trajectories.csv");
  const auto quiet_plain = ReadCsv(dir / "quiet-plain" / "trajectories.csv");
  ASSERT_EQ(quiet.rows.size(), quiet_plain.rows.size());
  size_t unequal = 0;
  for (size_t i = 0; i < quiet.rows.size(); ++i) {
    if (std::vector<std::string>(quiet.rows[i].begin(), quiet.rows[i].end() - 1) != quiet_plain.rows[i] &&
        unequal++ == 0) {
      ADD_FAILURE() << "first unequal row " << i;
    }
  }
  EXPECT_EQ(unequal, 0u);
}

// `dir`/name: the experiment `src` (a scenario folder's file) with its relative file names made
// absolute and `before` replaced by `after` (once each).
std::filesystem::path Variant(const TempDir& dir, const std::string& name, const std::filesystem::path& src,
                              const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string xml = ReadText(src);
  const std::string folder = src.parent_path().string() + "/";
  for (const std::string a : {"config=\"", "file=\""}) {
    const size_t at = xml.find(a);
    if (at != std::string::npos) xml.insert(at + a.size(), folder);
  }
  for (const auto& [before, after] : edits) {
    const size_t at = xml.find(before);
    EXPECT_NE(at, std::string::npos) << before;
    if (at != std::string::npos) xml.replace(at, before.size(), after);
  }
  WriteText(dir / name, xml);
  return dir / name;
}

std::filesystem::path PlatoonDir() { return testing::SourceDir() / "scenarios" / "platoon"; }

// Issue 28 item 3: the platoon's detection experiment with <mitigation detector="crosscheck"
// action="fusion"/> under attacks/v2v.xml (p4's beacon says p3 is 2 m/s faster, 40-100 s).
// Before: the fusion trusted the falsified beacons to the end (max error 120 m, 1098 of 1100
// steps beyond its 1.19 m bound) and p4 hit p3 at 46.6 s. Now the radar, consistent with itself
// since the anchor, contradicts the beacon-reckoned spacing, and the fusion leaves for its exit
// action: no collision with takeover (the default) or brake.
TEST(MitigationRun, FusionLeavesBeaconsTheRadarContradictsAndTheV2vAttackDoesNotCollide) {
  TempDir dir("fusion-v2v");
  const auto v2v = PlatoonDir() / "attacks" / "v2v.xml";
  for (const std::string exit : {"", "brake"}) {
    const std::string mitigation =
        exit.empty() ? "<mitigation detector=\"crosscheck\" action=\"fusion\"/>\n</experiment>"
                     : "<mitigation detector=\"crosscheck\" action=\"fusion\"><fusion exit=\"" + exit +
                           "\"/></mitigation>\n</experiment>";
    const auto e = Variant(dir, "e" + exit + ".xml", PlatoonDir() / "experiment_detect.xml",
                           {{"</experiment>", mitigation}});
    const auto out = dir / ("run" + exit);
    const auto r = RunCli("run " + Q(e) + " --attacks " + Q(v2v) + " --out " + Q(out) + " --no-progress");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Json s = Json::parse(ReadText(out / "summary.json"));
    SCOPED_TRACE(exit.empty() ? "takeover" : exit);
    EXPECT_TRUE(s["collisions"].empty()) << s["collisions"].dump();
    const Json& m = s["mitigation"];
    EXPECT_EQ(m["parameters"]["exit"], exit.empty() ? "takeover" : exit);
    EXPECT_EQ(m["vehicles"].size(), 1u) << m["vehicles"].dump();
    ASSERT_TRUE(m["vehicles"].contains("p4"));
    const Json& f = m["fusion"];
    EXPECT_EQ(f["exits"], 1);
    // It leaves within a second or two of the switch (0.5 s of contradiction in a row), while
    // its error is still a few metres, not the 120 m of trusting the beacons to the end.
    const double sw = m["first_switch_s"].get<double>(), ex = f["first_exit_s"].get<double>();
    // The crosscheck reads the law's beacons (no latency here): it alarms at the attack's
    // first step, 40.0 s (40.1 s while it had a link of its own, 0.1 s late).
    EXPECT_GE(sw, 40.0);
    EXPECT_LT(sw, 40.05);
    EXPECT_GE(ex, sw + 0.4);
    EXPECT_LT(ex, sw + 3.0);
    EXPECT_LT(f["max_error_m"].get<double>(), 10.0) << f.dump();
    // p4 keeps a physical gap: at least the closest approach without any mitigation (10.75 m)
    // less a few metres, never a collision.
    const auto t = ReadCsv(out / "trajectories.csv");
    const size_t cv = t.Column("vehicle"), cs = t.Column("spacing_m");
    double closest = INFINITY;
    for (const auto& row : t.rows) {
      if (row[cv] == "p4" && !row[cs].empty()) closest = std::min(closest, std::stod(row[cs]));
    }
    EXPECT_GT(closest, 5.0);
    std::cout << "exit " << (exit.empty() ? "takeover" : exit) << ": switch " << sw << " s, exit " << ex
              << " s, max error " << f["max_error_m"] << " m, p4's closest spacing " << closest << " m, ASV "
              << s["asv_mps"] << "\n";
  }
}

// Issue 28 item 11: trajectories.csv records what the law was fed (law_spacing_m,
// law_rel_speed_mps) besides what the attacked radar read (perceived_*), and the beacon the
// cooperative law received (beacon_speed_mps, beacon_accel_mps2, beacon_age_s).
TEST(MitigationRun, LawAndBeaconColumnsShowWhatTheLawWasFed) {
  TempDir dir("law-columns");
  const auto read = [&](const std::filesystem::path& e, const std::filesystem::path& attacks,
                        const std::string& name) {
    const auto r = RunCli("run " + Q(e) + " --attacks " + Q(attacks) + " --out " + Q(dir / name) + " --no-progress");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return ReadCsv(dir / name / "trajectories.csv");
  };
  // Case 5 (radar spacing 11 times the truth) on the paper string, per fallback.
  for (const std::string action : {"takeover", "fusion", "brake"}) {
    SCOPED_TRACE(action);
    const auto e = Variant(dir, action + ".xml", MitigateExperiment(),
                           {{"action=\"fusion\"", "action=\"" + action + "\""}});
    const auto t = read(e, Case("case5"), action);
    const size_t cv = t.Column("vehicle"), cs = t.Column("spacing_m"), cdv = t.Column("rel_speed_mps"),
                 cps = t.Column("perceived_spacing_m"), cpdv = t.Column("perceived_rel_speed_mps"),
                 cls = t.Column("law_spacing_m"), cldv = t.Column("law_rel_speed_mps"),
                 cfb = t.Column("fallback"), cb = t.Column("beacon_speed_mps");
    long fallback_rows = 0, normal_rows = 0;
    std::string last_fb = "0";
    long since_switch = 0;
    long v2_beacons = 0;
    for (const auto& row : t.rows) {
      // OVRV reads no beacon, but v2's crosscheck observer link receives them (issue 33: the
      // columns show it); the humans receive none.
      if (row[cv] == "v2") v2_beacons += row[cb].empty() ? 0 : 1;
      if (row[cv] != "v2") {
        EXPECT_EQ(row[cb], "") << "a human receives no beacon";
      }
      if (row[cv] != "v2") {
        EXPECT_EQ(row[cls], "") << "a human runs no ACC law";
        continue;
      }
      since_switch = row[cfb] == "1" ? (last_fb == "1" ? since_switch + 1 : 0) : 0;
      last_fb = row[cfb];
      if (row[cfb] == "0") {
        ++normal_rows;
        EXPECT_EQ(row[cls], row[cps]);  // the own law on the (attacked) radar
        EXPECT_EQ(row[cldv], row[cpdv]);
        continue;
      }
      ++fallback_rows;
      if (action == "takeover" && since_switch >= 15) {  // after the 1.5 s reaction time
        EXPECT_EQ(row[cls], row[cs]);  // the driver looks at the road
        EXPECT_EQ(row[cldv], row[cdv]);
      } else if (action == "fusion") {
        // s^ - B: within 2 B (at most 2.7 m here) of the truth, far from the 11-fold radar.
        EXPECT_NEAR(std::stod(row[cls]), std::stod(row[cs]), 2.7);
        if (std::stod(row[cps]) > 2.0 * std::stod(row[cs])) {
          EXPECT_NE(row[cls], row[cps]);
        }
      } else if (action == "brake") {
        EXPECT_EQ(row[cls], "");  // no law runs: the manoeuvre commands its deceleration
        EXPECT_EQ(row[cldv], "");
      }
    }
    EXPECT_GT(fallback_rows, 100);
    EXPECT_GT(normal_rows, 100);
    EXPECT_GT(v2_beacons, 1000);
  }
  // The V2V attack on the platoon: p4's received beacon says p3 drives 2 m/s faster during
  // [40, 100) s; the radar and so the perceived columns are untouched.
  const auto t = read(PlatoonDir() / "experiment.xml", PlatoonDir() / "attacks" / "v2v.xml", "v2v");
  const size_t ct = t.Column("time"), cv = t.Column("vehicle"), cspd = t.Column("speed_mps"),
               cdv = t.Column("rel_speed_mps"), cb = t.Column("beacon_speed_mps"),
               ca = t.Column("beacon_accel_mps2"), cage = t.Column("beacon_age_s");
  long attacked = 0, clean = 0;
  for (const auto& row : t.rows) {
    if (row[cv] == "p0") {
      EXPECT_EQ(row[cb], "") << "the leader receives no beacon";
      continue;
    }
    if (row[cb].empty()) continue;  // no beacon yet (the first step)
    ASSERT_FALSE(row[ca].empty());
    EXPECT_EQ(row[cage], "0");  // every step, no latency: SUMO's CACC
    const double time = std::stod(row[ct]);
    const double leader = std::stod(row[cspd]) + std::stod(row[cdv]);
    const double offset = std::stod(row[cb]) - leader;
    if (row[cv] == "p4" && time >= 40.0 - 1e-9 && time < 100.0 - 1e-9) {
      EXPECT_NEAR(offset, 2.0, 1e-9) << time;
      ++attacked;
    } else {
      EXPECT_NEAR(offset, 0.0, 1e-9) << row[cv] << " " << time;
      ++clean;
    }
  }
  EXPECT_EQ(attacked, 600);
  EXPECT_GT(clean, 1000);
}

TEST(MitigationRun, IntegratorsBetweenSamplesRefuseIt) {
  TempDir dir("mitigation-rk4");
  // experiment_mitigate.xml without noise (noise alone is refused by rk4 first).
  std::string xml = ReadText(MitigateExperiment());
  const auto cut = [&](const std::string& from, const std::string& to) {
    const size_t a = xml.find(from);
    xml.erase(a, xml.find(to, a) + to.size() - a);
  };
  cut("<noise", "/>");
  const std::string paper = PaperDir().string() + "/";
  for (const std::string f : {"paper.sumocfg", "attacks/baseline.xml"}) {
    xml.replace(xml.find("\"" + f + "\""), f.size() + 2, "\"" + paper + f + "\"");
  }
  WriteText(dir / "e.xml", xml);
  for (const std::string i : {"rk4", "dopri5"}) {
    const auto r = RunCli("run " + Q(dir / "e.xml") + " --engine ode --integrator " + i + " --out " +
                          Q(dir / i) + " --no-progress");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("e.xml:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("use --integrator euler"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / i));
  }
  const auto ok = RunCli("run " + Q(dir / "e.xml") + " --engine ode --out " + Q(dir / "euler") +
                         " --no-progress");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

}  // namespace
}  // namespace accattack
