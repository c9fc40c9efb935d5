// Issue 32: `acc-attack reproduce scenarios/platoon` writes the platoon tables (docs/platoon.md):
// the sinusoidal-leader platoon per controller with its string stability measured, the jamming
// benchmark and the message-attack catalogue. The numbers are checked against an independent
// computation from `acc-attack run`'s trajectories.csv of the same experiment, and against
// what the laws imply (a radar-only law is not touched by jamming; a frozen or replayed beacon
// disagrees with the radar, a delayed one does not reach the detector as such).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <utility>
#include <sstream>
#include <vector>

#include "test_util.h"

namespace accattack {
namespace {

using testing::Q;
using testing::ReadText;
using testing::RunCli;
using testing::TempDir;

// The table row of report.md that starts with `prefix` ("" if none), and its cells.
std::string Row(const std::string& report, const std::string& prefix) {
  const size_t at = report.find("\n" + prefix);
  if (at == std::string::npos) return "";
  return report.substr(at + 1, report.find('\n', at + 1) - at - 1);
}
std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream ss(row);
  std::string cell;
  std::getline(ss, cell, '|');  // before the first bar
  while (std::getline(ss, cell, '|')) {
    const size_t b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return cells;
}

// From trajectories.csv: {max_i A_i / A_{i-1}, A_7 / A_0} over p0..p7, A_i = max |v_i - v*| on
// [40, 80) s.
std::pair<double, double> SpeedGainsFromTrajectories(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header: time,vehicle,lane,pos_m,speed_mps,...
  std::map<std::string, double> amp;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string t, veh, lane, pos, speed;
    std::getline(ss, t, ',');
    std::getline(ss, veh, ',');
    std::getline(ss, lane, ',');
    std::getline(ss, pos, ',');
    std::getline(ss, speed, ',');
    const double time = std::stod(t);
    if (time < 40 - 1e-9 || time >= 80 - 1e-9) continue;
    amp[veh] = std::max(amp[veh], std::abs(std::stod(speed) - 100.0 / 3.6));
  }
  double gain = 0;
  for (int i = 1; i < 8; ++i) {
    gain = std::max(gain, amp["p" + std::to_string(i)] / amp["p" + std::to_string(i - 1)]);
  }
  return {gain, amp["p7"] / amp["p0"]};
}

TEST(Reproduce, PlatoonScenarioReportsTheControllerJammingAndMessageAttackTables) {
  TempDir dir("reproduce-platoon");
  const auto platoon = testing::SourceDir() / "scenarios" / "platoon";
  const auto r = RunCli("reproduce " + Q(platoon) + " --out " + Q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string whole = ReadText(dir / "out" / "report.md");
  const size_t section = whole.find("\n## Platoon (issue 32)");
  ASSERT_NE(section, std::string::npos) << whole;
  const std::string report = whole.substr(section);  // the rows below are the section's
  for (const char* t : {"### Sinusoidal leader, per controller", "### Jamming benchmark",
                        "### Message-attack catalogue"}) {
    EXPECT_NE(report.find(t), std::string::npos) << t;
  }
  // One row per controller; the leader's speed is 100 km/h +- 10 km/h sampled at 0.1 s.
  for (const char* law : {"CACC", "PlexeACC", "PATH", "Ploeg", "Flatbed"}) {
    const auto cells = Cells(Row(report, std::string("| ") + law + " | 25.01–30.55 | "));
    ASSERT_EQ(cells.size(), 12u) << law << "\n" << report;
    EXPECT_EQ(cells[9], "0") << law;  // no collision without an attack
  }
  // Ploeg's string-stability measure equals the one computed here from acc-attack run's
  // trajectories.csv of the same experiment (the report's runs are in memory).
  const auto run = RunCli("run " + Q(platoon / "sine" / "experiment_ploeg.xml") + " --out " +
                          Q(dir / "ploeg"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto [gain, string_gain] = SpeedGainsFromTrajectories(dir / "ploeg" / "trajectories.csv");
  char buf[32];
  const auto ploeg = Cells(Row(report, "| Ploeg | 25.01–30.55 | "));
  std::snprintf(buf, sizeof buf, "%.3f", gain);
  EXPECT_EQ(ploeg[3], buf);
  std::snprintf(buf, sizeof buf, "%.3f", string_gain);
  EXPECT_EQ(ploeg[4], buf);  // the string's order: p0 first (an in-memory run has no p0 position)
  EXPECT_GT(gain, 1.0);  // behind a 0.5 s engine lag, h = 0.5 s amplifies at 0.2 Hz
  // Jamming: PlexeACC reads no beacon, so every jamming row equals its attack-free row;
  // Ploeg's min spacing shrinks under the long jam (its fallback drops the feed-forward).
  const auto plexe_none = Cells(Row(report, "| PlexeACC | none | "));
  ASSERT_EQ(plexe_none.size(), 8u) << report;
  for (const char* jam : {"accel", "brake", "long"}) {
    auto cells = Cells(Row(report, std::string("| PlexeACC | ") + jam + " | "));
    ASSERT_EQ(cells.size(), 8u) << jam;
    cells[1] = "none";
    EXPECT_EQ(cells, plexe_none) << jam;
  }
  const auto ploeg_none = Cells(Row(report, "| Ploeg | none | "));
  const auto ploeg_long = Cells(Row(report, "| Ploeg | long | "));
  ASSERT_EQ(ploeg_long.size(), 8u) << report;
  EXPECT_LT(std::stod(ploeg_long[3]), std::stod(ploeg_none[3]) - 5.0);
  // The catalogue: the crosscheck detector alarms on freeze and replay, not on the attack-free
  // platoon; the radar-only detectors never see a message attack on CACC's beacons here.
  // (Columns by the header's names: more detectors may be added to sine/detect.xml.)
  const auto header = Cells(Row(report, "| attack | what | "));
  const auto col = [&header](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t crosscheck = col("crosscheck"), consistency = col("consistency");
  ASSERT_LT(crosscheck, header.size()) << report;
  ASSERT_LT(consistency, header.size()) << report;
  const auto base = Cells(Row(report, "| baseline | "));
  ASSERT_EQ(base.size(), header.size()) << report;
  EXPECT_EQ(base[crosscheck], "none / - / 0");
  for (const char* attack : {"freeze", "replay"}) {
    const auto cells = Cells(Row(report, std::string("| ") + attack + " | "));
    ASSERT_EQ(cells.size(), header.size()) << attack;
    EXPECT_NE(cells[crosscheck].rfind("none", 0), 0u) << attack << ": " << cells[crosscheck];
    EXPECT_EQ(cells[consistency], "none / - / 0") << attack;
  }
  for (const char* attack : {"delay", "jam"}) {
    EXPECT_FALSE(Row(report, std::string("| ") + attack + " | ").empty()) << attack;
  }
}

// A sine/ experiment without <metrics> (the window the string stability is measured over) is
// refused before any run, naming the file; nothing is written.
TEST(Reproduce, PlatoonSectionRefusesAnExperimentWithoutMetricsBeforeAnyRun) {
  TempDir dir("reproduce-platoon-bad");
  const auto platoon = testing::SourceDir() / "scenarios" / "platoon";
  std::filesystem::create_directories(dir / "scenario" / "attacks");
  std::filesystem::create_directories(dir / "scenario" / "sine");
  auto absolute = [](std::string text, const std::string& cfg, const std::filesystem::path& to) {
    const std::string attr = "config=\"" + cfg + "\"";
    text.replace(text.find(attr), attr.size(), "config=\"" + to.string() + "\"");
    return text;
  };
  testing::WriteText(dir / "scenario" / "experiment.xml",
                     absolute(ReadText(platoon / "experiment.xml"), "platoon.sumocfg",
                              platoon / "platoon.sumocfg"));
  std::filesystem::copy_file(platoon / "attacks" / "baseline.xml",
                             dir / "scenario" / "attacks" / "baseline.xml");
  std::string sine = absolute(ReadText(platoon / "sine" / "experiment_ploeg.xml"), "sine.sumocfg",
                              platoon / "sine" / "sine.sumocfg");
  const std::string add = "additional=\"ploeg.rou.xml\"";
  sine.replace(sine.find(add), add.size(),
               "additional=\"" + (platoon / "sine" / "ploeg.rou.xml").string() + "\"");
  const size_t m = sine.find("<metrics");
  ASSERT_NE(m, std::string::npos);
  sine.erase(m, sine.find("/>", m) + 2 - m);
  testing::WriteText(dir / "scenario" / "sine" / "experiment_ploeg.xml", sine);
  const auto r = RunCli("reproduce " + Q(dir / "scenario") + " --out " + Q(dir / "out"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("experiment_ploeg.xml: the platoon section needs a <metrics> element"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ran "), std::string::npos) << r.output;  // before any run
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.md"));
}

}  // namespace
}  // namespace accattack
