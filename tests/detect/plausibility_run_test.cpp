// The plausibility detector (issue 32) on real SUMO runs of scenarios/platoon: no false alarm
// on the attack-free platoon over 20 noise seeds (on the CACC law's link, and on observer links
// with beacon noise and latency), the replay message attack caught at its onset with the delay
// measured, ROC curves of a sweep, and a labelled dataset that marks message attacks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util.h"

namespace accattack {
namespace {

using testing::Q;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCli;
using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;
using Json = nlohmann::json;

std::filesystem::path Platoon() { return SourceDir() / "scenarios" / "platoon"; }
std::filesystem::path DetectExperiment() { return Platoon() / "experiment_detect.xml"; }

// experiment_detect.xml with SUMO's ACC instead of CACC: its law reads no beacons, so the
// crosscheck and plausibility detectors declare observer links (10 Hz, 0.1 s latency, 0.1 m/s
// beacon noise, seeded by the <noise> seed); `plausibility` replaces the detector's line.
std::string AccPlatoon(const std::string& plausibility) {
  std::string xml = ReadText(DetectExperiment());
  const auto replace = [&xml](const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) xml.replace(at, from.size(), to);
  };
  replace("model=\"CACC\" tau=\"0.6\" minGap=\"2.5\" length=\"5\" tauCACCToACC=\"1.0\"",
          "model=\"ACC\" tau=\"0.6\" minGap=\"2.5\" length=\"5\"");
  replace(" beaconRate=\"10\" beaconLatency=\"0\" beaconLoss=\"0\"", "");
  replace("config=\"platoon.sumocfg\"", "config=\"" + (Platoon() / "platoon.sumocfg").string() + "\"");
  replace("file=\"attacks/baseline.xml\"", "file=\"" + (Platoon() / "attacks" / "baseline.xml").string() + "\"");
  replace("<detector id=\"plausibility\" type=\"plausibility\" window=\"1\" threshold=\"0\"/>", plausibility);
  return xml;
}

// The replay attack of tests/channel: p4 receives p3's beacons of 2 s earlier, 40-100 s.
std::filesystem::path WriteReplay(const TempDir& dir) {
  WriteText(dir / "replay.xml",
            "<attacks>\n  <attack id=\"replay\" message=\"replay\" messageDelay=\"2\" vehicles=\"p4\" "
            "begin=\"40\" end=\"100\"/>\n</attacks>\n");
  return dir / "replay.xml";
}

// A 20-seed attack-free sweep of `experiment`; its results.csv.
testing::CsvTable Sweep20(const TempDir& dir, const std::string& name, const std::filesystem::path& experiment) {
  const std::filesystem::path study = dir / ("study_" + name + ".xml");
  WriteText(study, "<study experiment=\"" + experiment.string() +
                       "\">\n  <noiseSeeds from=\"1\" count=\"20\"/>\n</study>\n");
  const auto r = RunCli("sweep " + Q(study) + " --out " + Q(dir / name) +
                        " --jobs 2 --no-progress");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return ReadCsv(dir / name / "results.csv");
}

TEST(PlausibilityRun, NoFalseAlarmOnTheAttackFreePlatoonOverTwentyNoiseSeeds) {
  TempDir dir("plaus-quiet");
  WriteText(dir / "acc.xml", AccPlatoon("<detector id=\"plausibility\" type=\"plausibility\" threshold=\"0\"/>"));
  for (const auto& [name, experiment] :
       std::map<std::string, std::filesystem::path>{{"cacc", DetectExperiment()}, {"acc", dir / "acc.xml"}}) {
    const auto t = Sweep20(dir, name, experiment);
    ASSERT_EQ(t.rows.size(), 20u) << name;
    for (const auto& row : t.rows) {
      ASSERT_EQ(row[t.Column("status")], "ok");
      EXPECT_EQ(row[t.Column("detection.plausibility.alarms")], "0") << name << " seed " << row[t.Column("noise_seed")];
      EXPECT_EQ(row[t.Column("detection.plausibility.max_statistic")], "0") << name;
    }
  }
  // Negative control: the observer links deliver beacons (the checks do run): with maxSpeed
  // 20 m/s every vehicle's beacons of a 25 m/s leader fail the speed check.
  WriteText(dir / "slow.xml", AccPlatoon("<detector id=\"plausibility\" type=\"plausibility\" "
                                         "maxSpeed=\"20\" threshold=\"0\"/>"));
  const auto r = RunCli("run " + Q(dir / "slow.xml") + " --out " + Q(dir / "slow") + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json s = Json::parse(ReadText(dir / "slow" / "summary.json"))["detection"]["plausibility"];
  EXPECT_EQ(s["vehicles_alarmed"], 7) << s;
  EXPECT_EQ(s["first_alarm_s"], 0.1) << s;  // the first beacons arrive after the 0.1 s latency
  EXPECT_GT(s["checks_failed"]["speed"].get<long>(), 1000) << s;
}

TEST(PlausibilityRun, CatchesReplayAtItsOnset) {
  TempDir dir("plaus-replay");
  const auto r = RunCli("run " + Q(DetectExperiment()) + " --attacks " + Q(WriteReplay(dir)) + " --out " +
                        Q(dir / "out") + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json s = Json::parse(ReadText(dir / "out" / "summary.json"))["detection"]["plausibility"];
  // At 40 s p3 ends its 1 m/s^2 braking: its replayed beacon of 38 s says ~2 m/s more than the
  // one before it against a reported deceleration (speedChange), and a position ~35 m behind
  // where p4's radar sees it (range), at every replayed beacon.
  EXPECT_EQ(s["first_alarm_s"], 40.0) << s;
  EXPECT_EQ(s["delay_s"], 0.0) << s;
  EXPECT_EQ(s["false_alarms"], 0) << s;
  EXPECT_EQ(s["vehicles_alarmed"], 1) << s;
  EXPECT_EQ(s["checks_failed_attacked"]["speedChange"], 1) << s;
  EXPECT_GT(s["checks_failed_attacked"]["range"].get<long>(), 500) << s;  // of 600 beacons
  EXPECT_EQ(s["checks_failed"]["range"], 0) << s;
  // The alarm column: p4 alarms first at 40 s, no other vehicle ever.
  const auto t = ReadCsv(dir / "out" / "trajectories.csv");
  double first = NAN;
  for (const auto& row : t.rows) {
    if (row[t.Column("alarm_plausibility")] != "1") continue;
    EXPECT_EQ(row[t.Column("vehicle")], "p4");
    if (std::isnan(first)) first = std::stod(row[t.Column("time")]);
  }
  EXPECT_NEAR(first, 40.0, 1e-9);
}

// The other message attacks (issue 32), each on p4 from its onset: the first alarm as the checks'
// rules give it (noise seed 1).
TEST(PlausibilityRun, FirstAlarmOfEachMessageAttack) {
  TempDir dir("plaus-messages");
  struct Case {
    std::string attack;
    double first_s;
    const char* check;
  };
  const std::vector<Case> cases = {
      // p3 at a steady 25 m/s: no speed says anything, its 2 s old position does (50 m behind).
      {"message=\"replay\" messageDelay=\"2\" begin=\"110\" end=\"140\"", 110.0, "range"},
      // the 39.9 s position repeated: 0 m travelled in 0.1 s at ~15 m/s.
      {"message=\"freeze\" begin=\"40\" end=\"100\"", 40.0, "position"},
      // the first beacon held back arrives at 40.5 s, 0.5 s old (maxAge 0.3 s).
      {"message=\"delay\" messageDelay=\"0.5\" begin=\"40\" end=\"100\"", 40.5, "age"},
      // the last beacon arrived at 39.9 s: the silence exceeds maxInterval 1 s at 41.0 s.
      {"message=\"jam\" begin=\"40\" end=\"100\"", 41.0, "frequency"},
      // p3 "stopped" where it was at 39.9 s: at 40.0 s the radar sees it ~1.5 m further on.
      {"message=\"eventualStop\" begin=\"40\" end=\"100\"", 40.0, "range"},
      // a Sybil predecessor 10 m closer beside the true one: two beacons a step (minInterval).
      {"message=\"ghost\" ghostGap=\"-10\" ghostMode=\"add\" begin=\"40\" end=\"100\"", 40.0,
       "frequency"},
      // the ghost instead of p3, 10 m closer, braking at 3 m/s^2: its position against the radar.
      {"message=\"ghost\" ghostGap=\"-10\" ghostDecel=\"3\" ghostMode=\"replace\" begin=\"40\" "
       "end=\"100\"",
       40.0, "range"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto file = dir / ("a" + std::to_string(i) + ".xml");
    WriteText(file, "<attacks>\n  <attack id=\"m\" " + cases[i].attack + " vehicles=\"p4\"/>\n</attacks>\n");
    const auto out = dir / ("out" + std::to_string(i));
    const auto r = RunCli("run " + Q(DetectExperiment()) + " --attacks " + Q(file) + " --out " + Q(out) +
                          " --trajectories none --no-progress");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Json s = Json::parse(ReadText(out / "summary.json"))["detection"]["plausibility"];
    SCOPED_TRACE(cases[i].attack);
    EXPECT_NEAR(s["first_alarm_s"].get<double>(), cases[i].first_s, 1e-9) << s;
    EXPECT_EQ(s["vehicles_alarmed"], 1) << s;
    EXPECT_GE(s["checks_failed_attacked"][cases[i].check].get<long>(), 1) << s;
  }
}

// Bad thresholds are refused at load with file:line, the value and what was expected; nothing
// is written.
TEST(PlausibilityRun, RefusedAtLoadWithFileAndLine) {
  TempDir dir("plaus-refused");
  const std::string xml = ReadText(DetectExperiment());
  const std::string line = "<detector id=\"plausibility\" type=\"plausibility\" window=\"1\" threshold=\"0\"/>";
  const auto refused = [&](const std::string& attributes, const std::string& message) {
    std::string e = xml;
    e.replace(e.find(line), line.size(), "<detector id=\"plausibility\" type=\"plausibility\" " + attributes + "/>");
    // In the test's own folder (never the source tree), the SUMO config named by its absolute path.
    const std::string config = "config=\"platoon.sumocfg\"";
    e.replace(e.find(config), config.size(), "config=\"" + (Platoon() / "platoon.sumocfg").string() + "\"");
    const std::string attacks = "file=\"attacks/baseline.xml\"";
    if (const size_t at = e.find(attacks); at != std::string::npos) {
      e.replace(at, attacks.size(), "file=\"" + (Platoon() / "attacks" / "baseline.xml").string() + "\"");
    }
    WriteText(dir / "plausibility_refused_test.xml", e);
    const auto r = RunCli("run " + Q(dir / "plausibility_refused_test.xml") + " --out " + Q(dir / "out") +
                          " --no-progress");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("plausibility_refused_test.xml:32: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  };
  refused("threshold=\"0\" sigma=\"1\"", "unknown attribute 'sigma'");
  refused("threshold=\"0\" maxDecel=\"0\"", "maxDecel=0, expected a finite number > 0 and <= 20 [m/s^2]");
  refused("threshold=\"-1\"", "threshold=-1");
  // The law's link (10 Hz) against maxInterval 0.05 s: every honest gap would fail.
  refused("threshold=\"0\" minInterval=\"0.01\" maxInterval=\"0.05\"",
          "law's link (beaconRate 10, beaconLatency 0): its beacons come every 0.1 s, more than maxInterval=0.05 s");
}

TEST(PlausibilityRun, RocAndDatasetLabelMessageAttacks) {
  TempDir dir("plaus-dataset");
  WriteText(dir / "study.xml",
            "<study experiment=\"" + DetectExperiment().string() + "\">\n  <attackFiles values=\"" +
                (Platoon() / "attacks" / "baseline.xml").string() + " " + WriteReplay(dir).string() +
                "\"/>\n  <noiseSeeds values=\"1 2\"/>\n</study>\n");
  const auto r = RunCli("dataset " + Q(dir / "study.xml") + " --out " + Q(dir / "ds") + " --jobs 2 --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json m = Json::parse(ReadText(dir / "ds" / "manifest.json"));
  std::map<long, std::string> attack;
  for (const auto& run : m["runs"]) {
    const long i = run["run"].get<long>();
    attack[i] = run["attacks"].empty() ? "" : run["attacks"][0]["id"].get<std::string>();
    if (attack[i] == "replay") {
      EXPECT_EQ(run["attacks"][0]["type"], "replay");
      EXPECT_TRUE(run["attacks"][0]["in_stealthy_set"].is_null());
      EXPECT_EQ(run["attacks"][0]["message"]["kind"], "replay");
      EXPECT_EQ(run["attacks"][0]["message"]["delay_s"], 2.0);
      EXPECT_EQ(run["attacked_samples"], 600);  // p4 in [40, 100) s at 0.1 s
    }
  }
  const auto t = ReadCsv(dir / "ds" / "samples.csv");
  std::map<long, long> attacked;
  for (const auto& row : t.rows) {
    const long run = std::stol(row[t.Column("run")]);
    const double time = std::stod(row[t.Column("t")]);
    const bool in_window = row[t.Column("vehicle")] == "p4" && time >= 40.0 - 1e-9 && time < 100.0 - 1e-9;
    const bool replayed = attack[run] == "replay";
    EXPECT_EQ(row[t.Column("label")], replayed && in_window ? "1" : "0") << run << " " << time;
    if (replayed && row[t.Column("vehicle")] == "p4") {
      EXPECT_EQ(row[t.Column("attack_type")], "replay");
      EXPECT_EQ(row[t.Column("attack_in_set")], "");  // check does not decide a message attack
    }
    attacked[run] += row[t.Column("label")] == "1";
  }
  ASSERT_EQ(attacked.size(), 4u);
  // ROC of the same folder: the plausibility detector separates replay from the attack-free
  // runs (largest statistic 0 without attack, 1 with it).
  const auto roc = RunCli("roc " + Q(dir / "ds"));
  ASSERT_EQ(roc.exit_code, 0) << roc.output;
  const std::string md = ReadText(dir / "ds" / "roc" / "roc.md");
  EXPECT_NE(md.find("| plausibility | replay | 2 | 2 | 1 | 1 | 0 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace accattack
