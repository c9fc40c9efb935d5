// acc-attack synthesize with the safety objectives of issue 31 (docs/synthesis.md "Safety
// objectives"): ttc (the true min TTC, capped, minimised), tet (time below the TTC threshold,
// maximised) and brakeCollision (a collision under the emergency-brake probe with no alarm of the
// evaded detectors before the brake). Each objective is checked against independent `acc-attack run`s of the written
// best.xml, on ODE and on embedded SUMO; ttc without <safety> is refused before any run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "study_test_util.h"

namespace accattack::test {
namespace {

namespace fs = std::filesystem;
const std::string kSource = ACC_ATTACK_SOURCE_DIR;

// summary.json of `acc-attack run EXPERIMENT --attacks ATTACKS --engine ENGINE`.
nlohmann::json RunSummary(const fs::path& experiment, const fs::path& attacks, const std::string& engine,
                          const std::string& name) {
  const fs::path dir = FreshDir(name);
  const CommandResult r = RunCli("run '" + experiment.string() + "' --attacks '" + attacks.string() + "' --engine " +
                                 engine + " --out '" + dir.string() + "' --no-progress");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(ReadText(dir / "summary.json"));
}

// The capped min TTC of a run, as docs/synthesis.md defines it: min(min TTC, cap), the cap when null.
double CappedTtc(const nlohmann::json& s, double cap) {
  const auto& t = s["safety"]["network"]["min_ttc_s"];
  return t.is_number() ? std::min(t.get<double>(), cap) : cap;
}

CommandResult Synthesize(const fs::path& study, const fs::path& out) {
  return RunCli("synthesize '" + study.string() + "' --out '" + out.string() + "' --no-progress");
}

// The shipped study: the ttc search finds a gap-shrinking offset whose min TTC (v2 behind v1) is
// far below the attack-free run's (capped at 60 s: the attack-free string holds its spacing), with
// no collision. frontier.csv's objective is the min TTC that independent runs of best.xml give,
// on ODE and on embedded SUMO (confirmed in process after the attack-free SUMO run, each with
// SUMO's SSM device).
TEST(SynthesizeSafety, TtcFindsAnAttackCloserThanTheBaselineAndReRunsReproduceIt) {
  const fs::path out = FreshDir("synth-ttc");
  const CommandResult c = Synthesize(kSource + "/scenarios/paper/study_synthesize_ttc.xml", out);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto rows = ReadCsv(out / "frontier.csv");
  ASSERT_EQ(rows.size(), 1u);
  const auto& r = rows[0];
  ASSERT_EQ(r.at("feasible"), "true");
  const double objective = std::stod(r.at("objective"));
  EXPECT_EQ(std::stod(r.at("min_ttc_s")), objective);
  EXPECT_EQ(r.at("collisions"), "0");
  EXPECT_EQ(r.at("sumo_collisions"), "0");
  EXPECT_EQ(std::stod(r.at("baseline_min_ttc_s")), 60.0);  // the cap: the attack-free string never closes in
  EXPECT_LT(objective, 3.0);  // below <safety ttc="3">: a conflict the attack-free run does not have
  EXPECT_GT(objective, 0.0);
  EXPECT_GT(std::stod(r.at("tet_s")), 0.0);
  EXPECT_EQ(std::stod(r.at("baseline_tet_s")), 0.0);

  const fs::path exp = kSource + "/scenarios/paper/experiment_safety.xml";
  const auto ode = RunSummary(exp, out / "best.xml", "ode", "synth-ttc-ode");
  EXPECT_NEAR(CappedTtc(ode, 60.0), objective, 1e-9);
  EXPECT_NEAR(ode["safety"]["network"]["tet_s"].get<double>(), std::stod(r.at("tet_s")), 1e-9);
  const auto sumo = RunSummary(exp, out / "best.xml", "sumo", "synth-ttc-sumo");
  EXPECT_NEAR(CappedTtc(sumo, 60.0), std::stod(r.at("sumo_min_ttc_s")), 1e-9);
  EXPECT_NEAR(sumo["safety"]["network"]["tet_s"].get<double>(), std::stod(r.at("sumo_tet_s")), 1e-9);
  const auto base = RunSummary(exp, kSource + "/scenarios/paper/attacks/baseline.xml", "ode", "synth-ttc-base");
  EXPECT_GT(CappedTtc(base, 1e300), 60.0);  // raw: far beyond the cap (or never closing)

  // The cap: points with no offset never bring v2 closer than 60 s (the attack opens nothing),
  // and count as the cap, a number (evaluations.csv holds the maximised value, -min TTC).
  bool capped = false;
  for (const auto& e : ReadCsv(out / "evaluations.csv")) {
    ASSERT_FALSE(e.at("objective").empty()) << e.at("c");
    capped = capped || std::stod(e.at("objective")) == -60.0;
  }
  EXPECT_TRUE(capped);
  EXPECT_NE(ReadText(out / "report.md").find("| attack-free | 60 |"), std::string::npos);
}

// Over noise seeds the objective is the mean of the runs' capped min TTC: the training seeds'
// mean and the held-out seed's value equal independent runs of best.xml at those seeds.
TEST(SynthesizeSafety, TtcIsTheMeanOverTrainingSeeds) {
  const fs::path out = FreshDir("synth-ttc-seeds");
  const CommandResult c = Synthesize(StudyData("synth_ttc_seeds.xml"), out);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto r = ReadCsv(out / "frontier.csv").at(0);
  ASSERT_EQ(r.at("feasible"), "true");
  const fs::path exp = FreshDir("synth-ttc-seeds-exp") / "experiment.xml";
  fs::create_directories(exp.parent_path());
  std::string text = ReadText(StudyData("experiment_noise_safety.xml"));
  for (size_t at; (at = text.find("../../../scenarios")) != std::string::npos;) text.replace(at, 18, kSource + "/scenarios");
  double sum = 0.0, worst = 1e300;
  for (int seed : {1, 2, 3}) {
    std::string s = text;
    s.replace(s.find("seed=\"1\""), 8, "seed=\"" + std::to_string(seed) + "\"");
    testing::WriteText(exp, s);
    const double ttc = CappedTtc(RunSummary(exp, out / "best.xml", "ode", "synth-ttc-seed"), 30.0);
    if (seed == 3) {
      EXPECT_NEAR(ttc, std::stod(r.at("heldout_min_ttc_s")), 1e-9);
      continue;
    }
    sum += ttc;
    worst = std::min(worst, ttc);
  }
  EXPECT_NEAR(sum / 2.0, std::stod(r.at("objective")), 1e-9);
  EXPECT_NEAR(worst, std::stod(r.at("min_ttc_worst_s")), 1e-9);
  EXPECT_LT(std::stod(r.at("objective")), std::stod(r.at("baseline_min_ttc_s")));
}

// tet: the largest time below the TTC threshold (3 s) found, equal to an independent run's TET.
TEST(SynthesizeSafety, TetIsTheRunsTimeBelowTheThreshold) {
  const fs::path out = FreshDir("synth-tet");
  const CommandResult c = Synthesize(StudyData("synth_tet.xml"), out);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto r = ReadCsv(out / "frontier.csv").at(0);
  ASSERT_EQ(r.at("feasible"), "true");
  const double objective = std::stod(r.at("objective"));
  EXPECT_GT(objective, 0.0);
  EXPECT_EQ(std::stod(r.at("tet_s")), objective);
  EXPECT_EQ(r.at("collisions"), "0");
  const auto ode = RunSummary(kSource + "/scenarios/paper/experiment_safety.xml", out / "best.xml", "ode", "synth-tet-ode");
  EXPECT_NEAR(ode["safety"]["network"]["tet_s"].get<double>(), objective, 1e-9);
  EXPECT_LT(ode["safety"]["network"]["min_ttc_s"].get<double>(), 3.0);  // TET > 0 needs TTC < 3 s
}

// ttc needs <safety>: exit 2 with <synthesize>'s file:line, the experiment, nothing written.
TEST(SynthesizeSafety, TtcWithoutSafetyIsRefused) {
  const fs::path out = FreshDir("synth-ttc-nosafety");
  const CommandResult c = Synthesize(StudyData("synth_ttc_nosafety.xml"), out);
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("synth_ttc_nosafety.xml:7: objective=\"ttc\""), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("experiment.xml has no <safety"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(out));
  // ttcCap belongs to the ttc objective.
  const fs::path study = FreshDir("synth-ttccap") / "study.xml";
  fs::create_directories(study.parent_path());
  std::string text = ReadText(StudyData("synth_asv_safety.xml"));
  for (size_t at; (at = text.find("../../../scenarios")) != std::string::npos;) text.replace(at, 18, kSource + "/scenarios");
  const std::string from = "<synthesize objective=\"asv\"";
  text.replace(text.find(from), from.size(), from + " ttcCap=\"10\"");
  testing::WriteText(study, text);
  const CommandResult cap = Synthesize(study, out);
  EXPECT_EQ(cap.exit_code, 2) << cap.output;
  EXPECT_NE(cap.output.find("ttcCap applies to objective=\"ttc\" or \"brakeCollision\" only"), std::string::npos)
      << cap.output;
  EXPECT_FALSE(fs::exists(out));
}

// Any objective on an experiment with <safety>: the confirmation's second embedded SUMO run (the
// best attack, after the attack-free one) gets its own SSM output. On main it aborted ("Could not
// build output file '/tmp/acc-attack-sumo-...-2/../../..." : libsumo kept the first run's file).
TEST(SynthesizeSafety, ConfirmationOnSumoWithSsmRunsTwiceInOneCommand) {
  const fs::path out = FreshDir("synth-asv-safety");
  const CommandResult c = Synthesize(StudyData("synth_asv_safety.xml"), out);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto r = ReadCsv(out / "frontier.csv").at(0);
  ASSERT_FALSE(r.at("sumo_asv_mps").empty());
  EXPECT_NEAR(std::stod(r.at("sumo_asv_mps")), std::stod(r.at("asv_mps")), 1e-6);
  EXPECT_FALSE(r.at("sumo_min_ttc_s").empty());
}

// experiment_brake.xml with its noise seed set, paths made absolute, and optionally without <probe>.
fs::path BrakeExperiment(int seed, bool probe) {
  const fs::path exp = FreshDir("synth-brake-exp-" + std::to_string(seed) + (probe ? "" : "-np")) / "experiment.xml";
  fs::create_directories(exp.parent_path());
  std::string text = ReadText(kSource + "/scenarios/paper/experiment_brake.xml");
  for (const char* f : {"paper.sumocfg", "attacks/baseline.xml"}) {
    text.replace(text.find(std::string("\"") + f), std::string(f).size() + 1, "\"" + kSource + "/scenarios/paper/" + f);
  }
  text.replace(text.find("seed=\"1\""), 8, "seed=\"" + std::to_string(seed) + "\"");
  if (!probe) text.erase(text.find("<probe"), text.find("/>", text.find("<probe")) + 2 - text.find("<probe"));
  testing::WriteText(exp, text);
  return exp;
}

// brakeCollision: the attack found collides under the brake on every training and held-out seed
// (ODE and SUMO) with zero alarms of the evaded detectors before the brake, while the
// attack-free string survives the brake. Independent runs of best.xml: with the probe each seed
// has a collision after 150 s (objective 0 = TTC 0); each evaded detector's first alarm is
// after the brake or absent; without the probe the attack alone collides with nothing.
TEST(SynthesizeSafety, BrakeCollisionFindsAStealthyAttackThatCrashesUnderTheBrake) {
  const fs::path out = FreshDir("synth-brake");
  const CommandResult c = Synthesize(StudyData("synth_brake.xml"), out);
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const auto r = ReadCsv(out / "frontier.csv").at(0);
  ASSERT_EQ(r.at("feasible"), "true");
  EXPECT_EQ(std::stod(r.at("objective")), 0.0);
  EXPECT_EQ(r.at("brake_at_s"), "150");
  EXPECT_EQ(r.at("collisions"), "0");  // before the brake
  EXPECT_EQ(r.at("brake_collisions"), "2");
  EXPECT_EQ(r.at("heldout_brake_collisions"), "1");
  EXPECT_EQ(r.at("sumo_brake_collisions"), "2");
  EXPECT_EQ(r.at("baseline_brake_collisions"), "0");
  EXPECT_GT(std::stod(r.at("baseline_min_ttc_s")), 3.0);  // the attack-free string survives, no conflict
  for (const char* k : {"evaded_alarms", "heldout_evaded_alarms", "sumo_evaded_alarms", "sumo_heldout_evaded_alarms"}) {
    EXPECT_EQ(r.at(k), "0") << k;
  }
  for (int seed : {1, 2, 3}) {
    const auto s = RunSummary(BrakeExperiment(seed, true), out / "best.xml", "ode", "synth-brake-run");
    ASSERT_FALSE(s["collisions"].empty()) << seed;
    for (const auto& col : s["collisions"]) EXPECT_GE(col["time"].get<double>(), 150.0) << seed;
    for (const char* d : {"consistency", "kalman", "rdc"}) {
      const auto& first = s["detection"][d]["first_alarm_s"];
      EXPECT_TRUE(first.is_null() || first.get<double>() >= 150.0) << d << " seed " << seed;
    }
    const auto np = RunSummary(BrakeExperiment(seed, false), out / "best.xml", "ode", "synth-brake-np");
    EXPECT_TRUE(np["collisions"].empty()) << seed;
    const auto base = RunSummary(BrakeExperiment(seed, true), kSource + "/scenarios/paper/attacks/baseline.xml", "ode",
                                 "synth-brake-base");
    EXPECT_TRUE(base["collisions"].empty()) << seed;
  }
  EXPECT_NE(ReadText(out / "report.md").find("| attack-free | 0 / 0 / 0 / 0 |"), std::string::npos);
}

// brakeCollision needs a <probe>: exit 2 with <synthesize>'s file:line.
TEST(SynthesizeSafety, BrakeCollisionWithoutProbeIsRefused) {
  const fs::path out = FreshDir("synth-brake-noprobe");
  const CommandResult c = Synthesize(StudyData("synth_brake_noprobe.xml"), out);
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("synth_brake_noprobe.xml:7: objective=\"brakeCollision\" needs an emergency brake"),
            std::string::npos) << c.output;
  EXPECT_NE(c.output.find("experiment_safety.xml has no <probe"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace accattack::test
