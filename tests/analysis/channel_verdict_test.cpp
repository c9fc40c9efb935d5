// `acc-attack check --experiment`: the channels an attack touches and its verdict per detector
// (issue 33, plugin/check/channel_verdict.h), on scenarios/paper/experiment_detect.xml (OVRV on
// v2 with the four detectors; its crosscheck reads an observer link).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::Q;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

// detector id -> verdict of the one attack in `attack` (an <attack> element).
struct Verdicts {
  std::string channels;
  std::map<std::string, std::string> verdict;
  std::map<std::string, std::string> needs;
};

Verdicts Check(const TempDir& dir, const std::string& name, const std::string& attack) {
  const auto file = dir / (name + ".xml");
  WriteText(file, "<attacks>\n  " + attack + "\n</attacks>\n");
  const auto r = RunCli("check " + Q(file) + " --experiment " + Q(PaperDir() / "experiment_detect.xml") + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const auto& c = j["attacks"][0]["channels"];
  Verdicts v;
  v.channels = c["channels"];
  for (const auto& d : c["detectors"]) {
    v.verdict[d["detector"]] = d["verdict"];
    v.needs[d["detector"]] = d["needs"];
  }
  return v;
}

constexpr const char* kOffset =
    R"(<attack id="off" type="additive" spacing="-20" relativeSpeed="consistent" rampIn="60" rampShape="smooth" vehicles="v2" begin="40" end="300" )";

TEST(ChannelVerdict, RadarOnlyIsVisibleToTheCrosscheckTheConsistentTwoChannelAttackIsNot) {
  TempDir dir("channel-verdict");
  const Verdicts radar = Check(dir, "radar", std::string(kOffset) + "/>");
  EXPECT_EQ(radar.channels, "radar");
  EXPECT_EQ(radar.verdict.at("crosscheck"), "visible");
  EXPECT_EQ(radar.needs.at("crosscheck"), "radar+beacon");
  EXPECT_EQ(radar.verdict.at("consistency"), "not visible");  // switched off at 300 s, after the run's 200 s
  EXPECT_EQ(radar.verdict.at("rdc"), "not visible");      // in C
  const Verdicts both = Check(dir, "both", std::string(kOffset) + R"(leaderSpeed="consistent"/>)");
  EXPECT_EQ(both.channels, "radar+beacon");
  EXPECT_EQ(both.verdict.at("crosscheck"), "not visible");
  EXPECT_EQ(both.needs.at("consistency"), "radar");
  EXPECT_EQ(both.verdict.at("kalman"), "depends");  // the perceived leader's acceleration: a run decides
  // Switched off within the run: without rampOut a jump of the perceived spacing, with it not.
  std::string early = kOffset;
  early.replace(early.find("end=\"300\""), 9, "end=\"150\"");
  EXPECT_EQ(Check(dir, "early", early + "/>").verdict.at("consistency"), "depends");
  EXPECT_EQ(Check(dir, "out", early + R"(rampOut="40"/>)").verdict.at("consistency"), "not visible");
  // Case 3 (g1 = -0.9 s, g2 = -0.9 dv, switched on at 50 s): visible to the radar checks and,
  // its relative speed falsified by the radar alone, to the crosscheck.
  const Verdicts case3 = Check(dir, "case3",
                               R"(<attack id="c3" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv" vehicles="v2" begin="50" end="80"/>)");
  EXPECT_EQ(case3.verdict.at("consistency"), "visible");
  EXPECT_EQ(case3.verdict.at("kalman"), "visible");
  EXPECT_EQ(case3.verdict.at("crosscheck"), "visible");
  // A spacing-only offset: the crosscheck reads no spacing.
  const Verdicts spacing = Check(dir, "spacing",
                                 R"(<attack id="s" type="additive" spacing="-5" rampIn="30" vehicles="v2" begin="40" end="300"/>)");
  EXPECT_EQ(spacing.verdict.at("crosscheck"), "not visible");
  EXPECT_EQ(spacing.verdict.at("consistency"), "visible");
  // leaderSpeed functions do not reach an OVRV's observer link: harmless and unseen.
  const Verdicts beacon = Check(dir, "beacon", R"(<attack id="b" type="additive" leaderSpeed="2" vehicles="v2" begin="40" end="300"/>)");
  EXPECT_EQ(beacon.channels, "beacon");
  EXPECT_EQ(beacon.verdict.at("crosscheck"), "not visible");
}

// A message attack is outside sets C and D: check does not call it stealthy (JSON null, set
// "-"); the plausibility detector of the platoon's experiment gets its verdict (a 0.5 s delay is
// older than its maxAge 0.3 s: its age check).
TEST(ChannelVerdict, AMessageAttackIsNotCalledStealthyAndThePlausibilityDetectorHasAVerdict) {
  TempDir dir("channel-verdict-message");
  const auto file = dir / "delay.xml";
  WriteText(file, "<attacks>\n  <attack id=\"d\" message=\"delay\" messageDelay=\"0.5\" vehicles=\"p4\" "
                  "begin=\"40\" end=\"60\"/>\n</attacks>\n");
  const auto r = RunCli("check " + Q(file) + " --experiment " +
                        Q(testing::SourceDir() / "scenarios" / "platoon" / "experiment_detect.xml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = nlohmann::json::parse(r.output)["attacks"][0];
  EXPECT_TRUE(a["stealthy"].is_null()) << a["stealthy"];
  EXPECT_EQ(a["set"], "-");
  EXPECT_NE(a["verdict"].get<std::string>().find("message attack (delay)"), std::string::npos) << a["verdict"];
  std::map<std::string, std::string> verdict;
  for (const auto& d : a["channels"]["detectors"]) verdict[d["detector"]] = d["verdict"];
  ASSERT_EQ(verdict.count("plausibility"), 1u) << a["channels"];
  EXPECT_EQ(verdict.at("plausibility"), "visible");
  EXPECT_EQ(verdict.at("crosscheck"), "not visible");
}

}  // namespace
}  // namespace accattack
