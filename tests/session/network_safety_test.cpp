// Safety measures on network runs (issue 31): SUMO's SSM device is opt-in where it would go on
// every vehicle (<acc share|vType>), <safety ssm="false|true"> turns it off or on, and the
// network aggregates of summary.json "safety" count over the ACC vehicles, whatever vehicles
// carry a device (docs/metrics.md#sumos-ssm-device).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace accattack {
namespace {

using Json = nlohmann::json;

std::filesystem::path FreewayDir() { return testing::SourceDir() / "scenarios" / "freeway"; }

// `from` replaced by `to` in `text` (once; it must be there).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t p = text.find(from);
  if (p == std::string::npos) throw std::runtime_error("no " + from + " in the experiment");
  return text.replace(p, from.size(), to);
}

// experiment_small.xml (freeway_small, 20 % ACC by a share rule, 200 s) with `safety` added,
// written with absolute paths into `dir`.
std::filesystem::path SmallFreeway(const testing::TempDir& dir, const std::string& name,
                                   const std::string& safety) {
  std::string xml = testing::ReadText(FreewayDir() / "experiment_small.xml");
  xml = Replaced(xml, "config=\"freeway_small.sumocfg\"",
                 "config=\"" + (FreewayDir() / "freeway_small.sumocfg").string() + "\"");
  xml = Replaced(xml, "file=\"attacks/small_stealthy.xml\"",
                 "file=\"" + (FreewayDir() / "attacks" / "small_stealthy.xml").string() + "\"");
  xml = Replaced(xml, "</experiment>", "    " + safety + "\n</experiment>");
  const auto path = dir / (name + ".xml");
  testing::WriteText(path, xml);
  return path;
}

// The paper's experiment_safety.xml (v2 named by id) with `extra` attributes on <safety>.
std::filesystem::path PaperSafety(const testing::TempDir& dir, const std::string& name,
                                  const std::string& extra) {
  const auto paper = testing::PaperDir();
  std::string xml = testing::ReadText(paper / "experiment_safety.xml");
  xml = Replaced(xml, "config=\"paper.sumocfg\"",
                 "config=\"" + (paper / "paper.sumocfg").string() + "\"");
  xml = Replaced(xml, "file=\"attacks/baseline.xml\"",
                 "file=\"" + (paper / "attacks" / "baseline.xml").string() + "\"");
  xml = Replaced(xml, "range=\"100\"", "range=\"100\"" + extra);
  const auto path = dir / (name + ".xml");
  testing::WriteText(path, xml);
  return path;
}

Json RunExperiment(const std::filesystem::path& experiment, const std::filesystem::path& out,
         const std::string& options = "") {
  const auto res = testing::RunCli("run " + testing::Q(experiment) + " --out " + testing::Q(out) +
                                   " --no-progress " + options);
  EXPECT_EQ(res.exit_code, 0) << res.output;
  return Json::parse(testing::ReadText(out / "summary.json"));
}

// vehicles.csv: vehicle -> (depart_s, last time alive: arrive_s or the run's end).
std::map<std::string, std::pair<double, double>> Lifetimes(const std::filesystem::path& dir,
                                                           double end) {
  const testing::CsvTable t = testing::ReadCsv(dir / "vehicles.csv");
  const size_t id = t.Column("vehicle"), dep = t.Column("depart_s"), arr = t.Column("arrive_s");
  std::map<std::string, std::pair<double, double>> life;
  for (const auto& r : t.rows) life[r[id]] = {std::stod(r[dep]), r[arr].empty() ? end : std::stod(r[arr])};
  return life;
}

// Physically sane per-vehicle measures: TTC >= 0, DRAC >= 0 and below what any car can ask of
// its brakes short of a collision (this run has none), TET <= the vehicle's time in the run.
void ExpectSane(const Json& safety, const std::map<std::string, std::pair<double, double>>& life) {
  for (const auto& [id, v] : safety["vehicles"].items()) {
    ASSERT_TRUE(life.count(id)) << id << " is not a vehicle of vehicles.csv";
    const auto [depart, last] = life.at(id);
    if (!v["min_ttc_s"].is_null()) {
      EXPECT_GT(v["min_ttc_s"].get<double>(), 0.0) << id;
    }
    if (!v["max_drac_mps2"].is_null()) {
      EXPECT_GE(v["max_drac_mps2"].get<double>(), 0.0) << id;
      EXPECT_LT(v["max_drac_mps2"].get<double>(), 9.0) << id;
    }
    EXPECT_GE(v["tet_s"].get<double>(), 0.0) << id;
    EXPECT_LE(v["tet_s"].get<double>(), last - depart + 1e-9) << id;
    EXPECT_LE(v["tit_s2"].get<double>(), v["tet_s"].get<double>() * 3.0 + 1e-9) << id;  // ttc = 3
  }
}

TEST(NetworkSafety, ShareRuleRunsOurMeasuresWithoutSumosDeviceByDefault) {
  testing::TempDir dir("netsafe");
  const Json s = RunExperiment(SmallFreeway(dir, "default", "<safety/>"), dir / "run");
  const Json& safety = s["safety"];
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "sumo" / "ssm.xml"));
  EXPECT_TRUE(safety["ssm"].is_null());
  EXPECT_TRUE(safety["network"]["ssm_conflicts"].is_null());
  EXPECT_EQ(safety["network"]["acc_vehicles"], s["network"]["acc_vehicles"]);
  EXPECT_EQ(safety["vehicles"].size(), s["network"]["acc_vehicles"].get<size_t>());
  EXPECT_GT(safety["vehicles"].size(), 20u);
  ExpectSane(safety, Lifetimes(dir / "run", 200.0));
}

TEST(NetworkSafety, SsmFalseKeepsOurMeasuresAndDropsSumosDevice) {
  testing::TempDir dir("netsafe");
  const Json on = RunExperiment(PaperSafety(dir, "on", ""), dir / "on",
                      "--attacks " + testing::Q(testing::PaperDir() / "attacks" / "case5.xml"));
  const Json off = RunExperiment(PaperSafety(dir, "off", " ssm=\"false\""), dir / "off",
                       "--attacks " + testing::Q(testing::PaperDir() / "attacks" / "case5.xml"));
  EXPECT_TRUE(std::filesystem::exists(dir / "on" / "sumo" / "ssm.xml"));
  EXPECT_FALSE(std::filesystem::exists(dir / "off" / "sumo" / "ssm.xml"));
  EXPECT_EQ(on["safety"]["network"]["ssm_conflicts"], 2);
  EXPECT_TRUE(off["safety"]["ssm"].is_null());
  EXPECT_TRUE(off["safety"]["network"]["ssm_conflicts"].is_null());
  Json v2_on = on["safety"]["vehicles"]["v2"];
  v2_on.erase("ssm_conflicts");
  EXPECT_EQ(off["safety"]["vehicles"]["v2"], v2_on);  // our measures do not depend on SUMO's
  EXPECT_EQ(testing::ReadText(dir / "on" / "trajectories.csv"),
            testing::ReadText(dir / "off" / "trajectories.csv"));
}

TEST(NetworkSafety, SsmTrueOnAShareRuleCountsTheConflictsOfTheAccVehicles) {
  testing::TempDir dir("netsafe");
  // TTC threshold 10 s: enough encounters become conflicts on 154 departures.
  const Json s = RunExperiment(SmallFreeway(dir, "ssm", "<safety ttc=\"10\" ssm=\"true\"/>"), dir / "run");
  const Json& safety = s["safety"];
  ASSERT_TRUE(safety["ssm"].is_object());
  const Json& conflicts = safety["ssm"]["conflicts"];
  const auto life = Lifetimes(dir / "run", 200.0);
  long acc_ego = 0, human_ego = 0;
  for (const auto& c : conflicts) {
    const std::string ego = c["ego"], foe = c["foe"];
    EXPECT_TRUE(life.count(ego) && life.count(foe)) << ego << " / " << foe;
    if (!c["min_ttc_s"].is_null()) {
      EXPECT_GE(c["min_ttc_s"].get<double>(), 0.0) << ego;
    }
    if (!c["max_drac_mps2"].is_null()) {
      EXPECT_GE(c["max_drac_mps2"].get<double>(), 0.0) << ego;
    }
    EXPECT_LE(c["begin_s"].get<double>(), c["end_s"].get<double>()) << ego;
    const bool acc = safety["vehicles"].contains(ego);
    acc_ego += acc;
    human_ego += !acc;
    // SUMO's lead/follow encounter with the ACC vehicle as follower (type 2) is our pair: its
    // minimum lies at or above our minimum over the run (to SUMO's 2-decimal print).
    if (acc && c["min_ttc_type"] == 2 && !c["min_ttc_s"].is_null()) {
      EXPECT_GE(c["min_ttc_s"].get<double>() + 0.005 + 1e-9,
                safety["vehicles"][ego]["min_ttc_s"].get<double>()) << ego << " behind " << foe;
    }
  }
  // The device is on every vehicle (a share rule): humans' own conflicts are in the file, and
  // the network count is over the ACC vehicles only, the sum of the per-vehicle counts.
  EXPECT_GT(acc_ego, 0);
  EXPECT_GT(human_ego, 0);
  long per_vehicle = 0;
  for (const auto& [id, v] : safety["vehicles"].items()) per_vehicle += v["ssm_conflicts"].get<long>();
  EXPECT_EQ(safety["network"]["ssm_conflicts"], acc_ego);
  EXPECT_EQ(per_vehicle, acc_ego);
}

TEST(NetworkSafety, ABadSsmValueIsRefusedWithFileAndLine) {
  testing::TempDir dir("netsafe");
  const auto exp = SmallFreeway(dir, "bad", "<safety ssm=\"yes\"/>");
  const auto res = testing::RunCli("run " + testing::Q(exp) + " --out " + testing::Q(dir / "run"));
  EXPECT_NE(res.exit_code, 0);
  EXPECT_NE(res.output.find(exp.string() + ":"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("ssm=\"yes\": expected true or false"), std::string::npos) << res.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

}  // namespace
}  // namespace accattack
