#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "io/attack_loader.h"
#include "io/experiment.h"
#include "io/xml_file.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::TempDir;
using testing::WriteText;

// Loads and returns the error message ("" if it loaded).
std::string AttackError(const std::string& xml) {
  TempDir dir("attacks");
  WriteText(dir / "a.xml", xml);
  try {
    LoadAttacks(dir / "a.xml");
  } catch (const InvalidInput& e) {
    std::string msg = e.what();
    const std::string prefix = (dir / "a.xml").string() + ":";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message must start with file:line: " << msg;
    return msg.substr(prefix.size());
  }
  return "";
}

TEST(AttackLoader, LoadsPaperCase3) {
  const AttackSet set = LoadAttacks(PaperDir() / "attacks" / "case3.xml");
  ASSERT_EQ(set.attacks.size(), 1u);
  const SensorAttack& a = *set.attacks[0];
  EXPECT_EQ(a.id(), "case3");
  EXPECT_EQ(a.type(), AttackType::kAdditive);
  EXPECT_DOUBLE_EQ(a.window().begin, 50.0);
  EXPECT_DOUBLE_EQ(a.window().end, 80.0);
  EXPECT_DOUBLE_EQ((*a.g1())(10.0), -9.0);
  EXPECT_DOUBLE_EQ((*a.g2())(-1.0), 0.9);
  EXPECT_EQ(set.ForVehicle("v2"), &a);
  EXPECT_EQ(set.ForVehicle("v3"), nullptr);
}

// Issue 28 item 19: a number beyond a double is named as such (muParser took "1e400" for a
// variable), and a long expression is quoted by its start and length, not echoed whole.
TEST(AttackLoader, OverflowingNumbersAndLongExpressionsAreReportedClearly) {
  const std::string head = "<attacks>\n<attack id='a' type='additive' vehicles='v2' begin='50' end='80' spacing='";
  EXPECT_EQ(AttackError(head + "-1e400*s'/>\n</attacks>"),
            "2: <attack> attribute spacing: number 1e400 in expression '-1e400*s' is beyond the range of a "
            "double (largest about 1.8e308)");
  EXPECT_EQ(AttackError(head + "-1e300*s'/>\n</attacks>"), "");
  EXPECT_EQ(AttackError(head + "-1e-400*s'/>\n</attacks>"), "");  // underflows to 0: a number
  std::string big = "-0.5*s";
  while (big.size() < 800000) big += "+0*s";
  big += "+q";
  const std::string e = AttackError(head + big + "'/>\n</attacks>");
  EXPECT_LT(e.size(), 400u) << e.substr(0, 400);
  EXPECT_NE(e.find("'" + big.substr(0, 80) + "...' (" + std::to_string(big.size()) + " characters)"),
            std::string::npos) << e.substr(0, 400);
}

// Hostile pass: a table knot that overflows ('-90*1e306*1e3' is -inf) is named once, not with
// its file:line prefix repeated inside the message.
TEST(AttackLoader, AnOverflowingTableKnotIsLocatedOnce) {
  EXPECT_EQ(AttackError("<attacks>\n<attack id='a' type='additive' vehicles='v2' begin='50' end='80' "
                        "spacingTable='0:0 100:-90*1e306*1e3'/>\n</attacks>"),
            "2: <attack> spacingTable: '-90*1e306*1e3' is -inf, expected a finite number");
}

TEST(AttackLoader, ErrorsNameLineAndValue) {
  EXPECT_EQ(AttackError("<attacks>\n<attack id='a' type='additive' spacing='-s' vehicles='v2' "
                        "begin='80' end='50'/>\n</attacks>"),
            "2: <attack> end=50 must be greater than begin=80");
  EXPECT_EQ(AttackError("<attacks>\n\n<atack/>\n</attacks>"),
            "3: unknown element <atack> in <attacks> (allowed: <attack>)");
  std::string e = AttackError(
      "<attacks><attack id='a' type='additive' spacing='-s' vehicles='v2' begin='1' end='2' "
      "color='red'/></attacks>");
  EXPECT_NE(e.find("unknown attribute 'color'"), std::string::npos) << e;
  e = AttackError(
      "<attacks><attack id='a' type='additive' spacing='-0.9*q' vehicles='v2' begin='1' "
      "end='2'/></attacks>");
  EXPECT_NE(e.find("unknown variable 'q'"), std::string::npos) << e;
  e = AttackError(
      "<attacks><attack id='a' type='additive' spacing='-0.9*(s' vehicles='v2' begin='1' "
      "end='2'/></attacks>");
  EXPECT_NE(e.find("cannot parse expression"), std::string::npos) << e;
  e = AttackError(
      "<attacks><attack id='a' type='sideways' spacing='s' vehicles='v2' begin='1' "
      "end='2'/></attacks>");
  EXPECT_NE(e.find("type=\"sideways\""), std::string::npos) << e;
  e = AttackError(
      "<attacks><attack id='a' type='additive' spacing='s' vehicles='v2' begin='one' "
      "end='2'/></attacks>");
  EXPECT_NE(e.find("begin=\"one\" is not a finite number"), std::string::npos) << e;
  e = AttackError("<attacks><attack id='a' type='additive' vehicles='v2' begin='1' end='2'/></attacks>");
  EXPECT_NE(e.find("falsifies nothing"), std::string::npos) << e;
  e = AttackError("<attacks><attack id='a' type='additive' spacing='s' vehicles='v2' begin='1' "
                  "end='2'/>\n<attack id='b' type='additive' spacing='s' vehicles='v2' "
                  "begin='5' end='6'/></attacks>");
  EXPECT_NE(e.find("already attacked by 'a'"), std::string::npos) << e;
  e = AttackError("<attacks><attack id='a' type='additive' spacing='s'");
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
}

std::string ExperimentError(const std::string& body, const std::string& attacks = "") {
  TempDir dir("exp");
  // Reuse the paper's SUMO scenario through an absolute path.
  std::string xml = body;
  const std::string cfg = (PaperDir() / "paper.sumocfg").string();
  for (size_t p; (p = xml.find("@CFG@")) != std::string::npos;) xml.replace(p, 5, cfg);
  WriteText(dir / "e.xml", xml);
  if (!attacks.empty()) WriteText(dir / "a.xml", attacks);
  try {
    LoadExperiment(dir / "e.xml");
  } catch (const InvalidInput& e) {
    std::string msg = e.what();
    const std::string prefix = dir.path().string() + "/";
    if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
    return msg;
  }
  return "";
}

const char* kGood = R"(<experiment>
  <sumo config="@CFG@" step-length="0.1" end="200"/>
  <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"/>
  <acc vehicles="v2" controller="ovrv"/>
  <profile vehicles="v1" speed="21"/>
  <metrics asvVehicles="v2 v3" asvBegin="50" asvEnd="200" referenceSpeed="21"/>
</experiment>)";

TEST(ExperimentLoader, LoadsThePaperExperiment) {
  const Experiment exp = LoadExperiment(PaperDir() / "experiment.xml");
  EXPECT_DOUBLE_EQ(exp.step_length, 0.1);
  EXPECT_DOUBLE_EQ(exp.end, 200.0);
  ASSERT_NE(exp.ControllerFor("v2"), nullptr);
  EXPECT_EQ(exp.ControllerFor("v3"), nullptr);
  ASSERT_NE(exp.ProfileFor("v1"), nullptr);
  EXPECT_DOUBLE_EQ((*exp.ProfileFor("v1")->speed)(10.0), 21.0);
  ASSERT_TRUE(exp.metrics.has_value());
  EXPECT_EQ(exp.metrics->asv_vehicles.size(), 9u);
  EXPECT_TRUE(exp.attacks.attacks.empty());
  EXPECT_EQ(ExperimentError(kGood), "");
}

TEST(ExperimentLoader, OverrideReplacesAttacks) {
  const Experiment exp =
      LoadExperiment(PaperDir() / "experiment.xml", PaperDir() / "attacks" / "case5.xml");
  ASSERT_EQ(exp.attacks.attacks.size(), 1u);
  EXPECT_EQ(exp.attacks.attacks[0]->id(), "case5");
}

TEST(ExperimentLoader, RejectsWhatItDoesNotUnderstand) {
  std::string g = kGood;
  EXPECT_EQ(ExperimentError(std::string(g).replace(g.find("<acc "), 5, "<acd ")),
            "e.xml:4: unknown element <acd> in <experiment> (allowed: <sumo>, <controller>, "
            "<acc>, <profile>, <attacks>, <metrics>, <output>, <fuel>, <noise>, <detector>, "
            "<mitigation>, <safety>, <probe>)");
  std::string e = ExperimentError(std::string(g).replace(g.find("k1="), 3, "kk="));
  EXPECT_NE(e.find("e.xml:3: <controller> unknown attribute 'kk'"), std::string::npos) << e;
  e = ExperimentError(std::string(g).replace(g.find("k2=\"0.13\""), 9, "k2=\"-1\""));
  EXPECT_NE(e.find("e.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("k2 = -1"), std::string::npos) << e;
  e = ExperimentError(std::string(g).replace(g.find("model=\"OVRV\""), 12, "model=\"PID\""));
  EXPECT_NE(e.find("model=\"PID\": expected OVRV, IDM, ACC, CACC, linear, expression, PlexeACC, "
                   "Ploeg, PATH, Flatbed or Consensus"),
            std::string::npos)
      << e;
  e = ExperimentError(std::string(g).replace(g.find("asvEnd=\"200\""), 12, "asvEnd=\"20\""));
  EXPECT_NE(e.find("e.xml:6: <metrics> asvEnd=20 must be greater than asvBegin=50"),
            std::string::npos)
      << e;
  e = ExperimentError(std::string(g).replace(g.find("end=\"200\""), 9, "end=\"-5\""));
  EXPECT_NE(e.find("e.xml:2: <sumo> end=-5, expected > 0"), std::string::npos) << e;
  e = ExperimentError(std::string(g).replace(g.find("speed=\"21\""), 10, "speed=\"21*u\""));
  EXPECT_NE(e.find("unknown variable 'u'"), std::string::npos) << e;
}

std::string WithLine(const std::string& line) {
  std::string g = kGood;
  return g.replace(g.find("</experiment>"), 13, line + "\n</experiment>");
}

// Issue 28 item 18: a CACC whose beacons arrive at least as old as its timeout would never
// cooperate (every beacon stale): refused with file:line, the two values and the rule.
TEST(ExperimentLoader, RefusesACaccWhoseBeaconsCanNeverBeFresh) {
  const auto cacc = [](const std::string& link) {
    std::string g = kGood;
    const std::string ovrv = R"(<controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"/>)";
    return g.replace(g.find(ovrv), ovrv.size(), R"(<controller id="ovrv" model="CACC" )" + link + "/>");
  };
  EXPECT_EQ(ExperimentError(cacc(R"(beaconLatency="0.5" beaconTimeout="1")")), "");
  for (const std::string link : {R"(beaconLatency="5" beaconTimeout="1")", R"(beaconLatency="1")"}) {
    const std::string e = ExperimentError(cacc(link));
    EXPECT_EQ(e.rfind("e.xml:3: <controller> V2V beaconLatency=", 0), 0u) << e;
    EXPECT_NE(e.find("is not less than beaconTimeout=1 s"), std::string::npos) << e;
    EXPECT_NE(e.find("expected beaconLatency < beaconTimeout"), std::string::npos) << e;
  }
}

// Hostile pass: beacons are delivered at steps, so at 0.1 s steps a latency of 0.95 s arrives
// 1.0 s old and 0.005 s arrives 0.1 s old. With a timeout below that age (0.99 s, 0.01 s) no
// beacon is ever fresh, although latency < timeout: before this check both ran silently as
// radar-only ACCs (the platoon's ASV 3.18 m/s in both, against 3.74 with timeout 1 s).
TEST(ExperimentLoader, RefusesACaccWhoseBeaconsArriveStaleAtTheStepLength) {
  const auto cacc = [](const std::string& link) {
    std::string g = kGood;
    const std::string ovrv = R"(<controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"/>)";
    return g.replace(g.find(ovrv), ovrv.size(), R"(<controller id="ovrv" model="CACC" )" + link + "/>");
  };
  EXPECT_EQ(ExperimentError(cacc(R"(beaconLatency="0.95" beaconTimeout="1")")), "");
  EXPECT_EQ(ExperimentError(cacc(R"(beaconLatency="0.1" beaconTimeout="0.1000001")")), "");
  EXPECT_EQ(ExperimentError(cacc(R"(beaconLatency="0" beaconTimeout="0.01")")), "");
  for (const auto& [link, age] : std::vector<std::pair<std::string, std::string>>{
           {R"(beaconLatency="0.95" beaconTimeout="0.99")", "arrives 1 s old"},
           {R"(beaconLatency="0.005" beaconTimeout="0.01")", "arrives 0.1 s old"}}) {
    const std::string e = ExperimentError(cacc(link));
    EXPECT_EQ(e.rfind("e.xml:3: <controller> V2V beaconLatency=", 0), 0u) << e;
    EXPECT_NE(e.find(age + " at step-length 0.1 s"), std::string::npos) << e;
    EXPECT_NE(e.find("more than beaconTimeout="), std::string::npos) << e;
  }
}

// Issue 28 item 19: a missing action has one file:line prefix; "kalman,,rdc" is no list.
TEST(ExperimentLoader, MitigationListsAndMissingActionsSayWhatIsWrong) {
  const std::string det =
      "<detector id=\"rdc\" type=\"rdc\" window=\"1\" threshold=\"0.5\"/>\n"
      "<detector id=\"kalman\" type=\"crosscheck\" threshold=\"10\"/>\n";  // lines 7 and 8
  const auto err = [&](const std::string& mitigation) { return ExperimentError(WithLine(det + mitigation)); };
  EXPECT_EQ(err(R"(<mitigation detector="kalman" action="brake"/>)"), "");
  EXPECT_EQ(err(R"(<mitigation detector="kalman, rdc" action="brake"/>)"), "");
  EXPECT_EQ(err(R"(<mitigation detector="kalman"/>)"),
            "e.xml:9: <mitigation> is missing the required attribute 'action'");
  for (const std::string list : {"kalman,,rdc", ",kalman", "kalman,", "kalman, ,rdc"}) {
    EXPECT_EQ(err("<mitigation detector=\"" + list + "\" action=\"brake\"/>"),
              "e.xml:9: <mitigation> detector=\"" + list + "\": an empty name between commas, expected "
              "ID[,ID] (detector ids separated by single commas)");
  }
}

TEST(ExperimentLoader, NoiseAndDetectors) {
  const Experiment exp = LoadExperiment(PaperDir() / "experiment_detect.xml");
  EXPECT_DOUBLE_EQ(exp.noise.sigma_s_m, 0.2);
  EXPECT_DOUBLE_EQ(exp.noise.sigma_dv_mps, 0.1);
  ASSERT_EQ(exp.detectors.size(), 4u);
  EXPECT_EQ(exp.detectors[1].type, DetectorType::kKalman);
  // falseAlarm becomes the chi-square quantile of 2N = 20 dof (window 1 s at 0.1 s steps).
  EXPECT_NEAR(Chi2SurvivalEven(exp.detectors[1].threshold, 20), 1e-9, 1e-15);
  EXPECT_EQ(ExperimentError(WithLine(R"(<noise spacing="0.2" relativeSpeed="0.1" seed="3"/>)")), "");
  std::string e = ExperimentError(WithLine(R"(<noise spacing="-1"/>)"));
  EXPECT_NE(e.find("e.xml:7: <noise> spacing=-1, expected a standard deviation >= 0"),
            std::string::npos) << e;
  e = ExperimentError(WithLine(R"(<detector id="k" type="kalman" window="1"/>)"));
  EXPECT_NE(e.find("e.xml:7: <detector> needs exactly one of threshold"), std::string::npos) << e;
  e = ExperimentError(WithLine(R"(<detector id="c" type="consistency" threshold="5" rate="10"/>)"));
  EXPECT_NE(e.find("e.xml:7: <detector> unknown attribute 'rate'"), std::string::npos) << e;
  e = ExperimentError(WithLine(R"(<detector id="c" type="cusum" threshold="5"/>)"));
  EXPECT_NE(e.find("type=\"cusum\", expected consistency, kalman, rdc, crosscheck or plausibility"),
            std::string::npos) << e;
  e = ExperimentError(WithLine(R"(<detector id="c" type="consistency" threshold="5" sigma="0"/>)"));
  EXPECT_NE(e.find("e.xml:7: detector 'c' sigma=0, expected a finite number > 0"), std::string::npos) << e;
  e = ExperimentError(WithLine("<detector id=\"c\" type=\"rdc\" threshold=\"0.5\"/>\n"
                               "<detector id=\"c\" type=\"rdc\" threshold=\"0.5\"/>"));
  EXPECT_NE(e.find("e.xml:8: <detector> duplicate detector id 'c'"), std::string::npos) << e;
}

// <mitigation> (issue 22): its detectors must be declared, the fusion needs a crosscheck
// detector, every attribute has a range, unknown attributes and children are refused.
TEST(ExperimentLoader, Mitigation) {
  const Experiment exp = LoadExperiment(PaperDir() / "experiment_mitigate.xml");
  ASSERT_TRUE(exp.mitigation.has_value());
  const MitigationSpec& m = *exp.mitigation;
  EXPECT_EQ(m.action, FallbackKind::kFusion);
  EXPECT_EQ(m.detectors, std::vector<std::string>{"crosscheck"});
  EXPECT_EQ(m.detector_index, std::vector<size_t>{3});
  EXPECT_EQ(m.fusion.beacon_index, 3u);
  EXPECT_DOUBLE_EQ(m.hold_s, 10.0);
  EXPECT_DOUBLE_EQ(m.takeover.decel_max_mps2, 9.0);
  EXPECT_FALSE(LoadExperiment(PaperDir() / "experiment_detect.xml").mitigation.has_value());

  const std::string det =
      "<detector id=\"rdc\" type=\"rdc\" window=\"1\" threshold=\"0.5\"/>\n"
      "<detector id=\"cc\" type=\"crosscheck\" threshold=\"10\"/>\n";  // lines 7 and 8
  const auto err = [&](const std::string& mitigation) { return ExperimentError(WithLine(det + mitigation)); };
  EXPECT_EQ(err(R"(<mitigation detector="rdc, cc" action="fusion"/>)"), "");
  EXPECT_EQ(err(R"(<mitigation detector="rdc" action="brake"><brake decel="3" speed="10"/></mitigation>)"), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"(<mitigation detector="kalman" action="takeover"/>)",
       "e.xml:9: <mitigation> detector 'kalman' is not declared by a <detector> element"},
      {R"(<mitigation detector="rdc,rdc" action="takeover"/>)", "e.xml:9: <mitigation> detector 'rdc' is named twice"},
      {R"(<mitigation detector="" action="takeover"/>)", "names no detector"},
      {R"(<mitigation detector="rdc" action="stop"/>)",
       "action=\"stop\", expected takeover, conservative, fusion or brake"},
      {R"(<mitigation detector="rdc" action="brake" delay="1"/>)", "e.xml:9: <mitigation> unknown attribute 'delay'"},
      {R"(<mitigation detector="rdc" action="brake" hold="-1"/>)", "e.xml:9: <mitigation> hold=-1, expected >= 0"},
      {R"(<mitigation detector="rdc" action="brake"><stop/></mitigation>)", "unknown element <stop> in <mitigation>"},
      {R"(<mitigation detector="rdc" action="brake"><brake/><brake/></mitigation>)",
       "second <brake> in <mitigation>; only one is allowed"},
      {R"(<mitigation detector="rdc" action="brake"><brake decel="0"/></mitigation>)",
       "e.xml:9: brake: decel = 0, expected a finite number > 0 and <= 20 [m/s^2]"},
      {R"(<mitigation detector="rdc" action="takeover"><takeover reactionTime="100"/></mitigation>)",
       "takeover: reactionTime = 100, expected a finite number >= 0 and <= 60 [s]"},
      {R"(<mitigation detector="rdc" action="takeover"><takeover T="-1"/></mitigation>)", "IDM: T = -1"},
      {R"(<mitigation detector="rdc" action="conservative"><conservative extraGap="-5"/></mitigation>)",
       "conservative: extraGap = -5"},
      {R"(<mitigation detector="rdc" action="fusion"><fusion sigmas="0"/></mitigation>)", "fusion: sigmas = 0"},
      {R"(<mitigation detector="rdc" action="fusion"><fusion beacon="rdc"/></mitigation>)",
       "e.xml:9: <fusion beacon=\"rdc\">: detector 'rdc' is a rdc detector; the beacons are a crosscheck detector's"},
      {R"(<mitigation detector="rdc" action="fusion"><fusion beacon="x"/></mitigation>)", "no detector 'x'"},
      {R"(<mitigation detector="rdc" action="fusion"><fusion exit="conservative"/></mitigation>)",
       "e.xml:9: <fusion> exit=\"conservative\", expected takeover or brake"},
      {R"(<mitigation detector="rdc" action="fusion"><fusion exitAfter="-1"/></mitigation>)",
       "fusion: exitAfter = -1, expected a finite number >= 0 and <= 60 [s]"},
  };
  EXPECT_EQ(err(R"(<mitigation detector="cc" action="fusion"><fusion exit="brake" exitAfter="0"/></mitigation>)"), "");
  EXPECT_EQ(m.fusion.exit, FallbackKind::kTakeover);  // the defaults
  EXPECT_DOUBLE_EQ(m.fusion.exit_after_s, 0.5);
  for (const auto& [xml, expected] : cases) {
    const std::string e = err(xml);
    EXPECT_NE(e.find(expected), std::string::npos) << xml << "\n  gave: " << e;
  }
  // The fusion reads a crosscheck detector's beacons: without one it is refused.
  std::string e = ExperimentError(WithLine(
      "<detector id=\"rdc\" type=\"rdc\" window=\"1\" threshold=\"0.5\"/>\n"
      "<mitigation detector=\"rdc\" action=\"fusion\"/>"));
  EXPECT_NE(e.find("e.xml:8: the fusion action reads the V2X beacons of a crosscheck detector: the "
                   "experiment has 0"),
            std::string::npos) << e;
}

TEST(ExperimentLoader, UnknownVehiclesAreCaughtBeforeTheRun) {
  std::string g = kGood;
  std::string e = ExperimentError(std::string(g).replace(g.find("vehicles=\"v2\""), 13,
                                                         "vehicles=\"v2 v42\""));
  EXPECT_NE(e.find("e.xml:4: vehicle 'v42' is not defined by the scenario"), std::string::npos)
      << e;
  e = ExperimentError(std::string(g).replace(g.find("asvVehicles=\"v2 v3\""), 19,
                                             "asvVehicles=\"v2 car3\""));
  EXPECT_NE(e.find("e.xml:6: vehicle 'car3'"), std::string::npos) << e;
  // A vehicle named in the attack file.
  g.replace(g.find("<metrics"), 0, "<attacks file=\"a.xml\"/>\n  ");
  e = ExperimentError(g,
                      "<attacks>\n<attack id='x' type='additive' spacing='-s' vehicles='v2 v99' "
                      "begin='1' end='2'/></attacks>");
  EXPECT_NE(e.find("a.xml:2: vehicle 'v99' is not defined by the scenario"), std::string::npos)
      << e;
  e = ExperimentError(g,
                      "<attacks>\n<attack id='x' type='additive' spacing='-s' vehicles='v3' "
                      "begin='1' end='2'/></attacks>");
  EXPECT_NE(e.find("a.xml:2: attack 'x' targets vehicle 'v3', which is not an ACC vehicle"),
            std::string::npos)
      << e;
}

TEST(ExperimentLoader, MissingSumoConfig) {
  std::string g = kGood;
  const std::string e =
      ExperimentError(std::string(g).replace(g.find("@CFG@"), 5, "nowhere.sumocfg"));
  EXPECT_NE(e.find("e.xml:2: <sumo> config=\"nowhere.sumocfg\""), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

// Issue 19: the loaders of acc-attack's own files refuse text that is not UTF-8 and XML that
// pugixml would accept but is not XML (or silently rewrites), with file:line.
const char* kAttackLine =
    "<attack id='a' type='additive' spacing='-0.9*s' vehicles='v2' begin='50' end='80'/>";

std::string AttackWith(const std::string& attack_line, const std::string& after_root = "") {
  return "<attacks>\n" + attack_line + "\n</attacks>\n" + after_root;
}

TEST(OwnFiles, RefuseTextThatIsNotUtf8) {
  std::string a = kAttackLine;
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='caf\xe9'"))),
            "2: byte 0xE9 is not UTF-8 (acc-attack reads its own files as UTF-8 only: save the "
            "file as UTF-8)");
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("-0.9*s"), 6, "-0.9*s\xff"))),
            "2: byte 0xFF is not UTF-8 (acc-attack reads its own files as UTF-8 only: save the "
            "file as UTF-8)");
  // Overlong forms and encoded surrogates are not UTF-8 either; U+00E9 written as UTF-8 is fine.
  EXPECT_NE(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='\xc0\xaf'")))
                .find("byte 0xC0 is not UTF-8"), std::string::npos);
  EXPECT_NE(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='\xed\xa0\x80'")))
                .find("byte 0xED is not UTF-8"), std::string::npos);
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='caf\xc3\xa9'"))),
            "");
  // A character reference to a surrogate would write invalid UTF-8 into the id.
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='a&#xD800;'"))),
            "2: <attack> attribute id: character reference &#xD800; names a character XML forbids");
  // The same in an experiment: a Latin-1 controller id.
  std::string g = kGood;
  const std::string e =
      ExperimentError(std::string(g).replace(g.find("id=\"ovrv\""), 9, "id=\"\xf6vrv\""));
  EXPECT_EQ(e.rfind("e.xml:3: byte 0xF6 is not UTF-8", 0), 0u) << e;
}

// Hostile pass: an attribute given twice is not well-formed XML, but pugixml keeps both and the
// loaders read the first: <attack ... end='80' end='60'> ran the window [50, 80) silently (as
// <synthesize global="GN_ISRES" ... global="GN_AGS"> searched with GN_ISRES).
TEST(OwnFiles, RefuseAnAttributeGivenTwice) {
  const std::string a = kAttackLine;
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("end='80'"), 8, "end='80' end='60'"))),
            "2: <attack> attribute end is given twice (\"80\" and \"60\"); an XML element names each "
            "attribute once");
  std::string g = kGood;
  const std::string e = ExperimentError(
      std::string(g).replace(g.find("tau=\"1.71\""), 10, "tau=\"1.71\" k1=\"0.5\""));
  EXPECT_EQ(e.rfind("e.xml:3: <controller> attribute k1 is given twice (\"0.02\" and \"0.5\")", 0), 0u) << e;
}

TEST(OwnFiles, RefuseMalformedXmlThatPugixmlAccepts) {
  const std::string a = kAttackLine;
  EXPECT_EQ(AttackError(AttackWith(a, "<attacks/>\n")),
            "4: second root element <attacks> after <attacks> (an XML file has one root element)");
  EXPECT_EQ(AttackError(AttackWith(a, "trailing\n")), "4: text outside the root element");
  EXPECT_EQ(AttackError("stray <attacks>\n" + a + "\n</attacks>\n"),
            "1: text outside the root element");
  // &#0; would cut the id short ("ab" instead of "ab&#0;cd"), silently.
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='ab&#0;cd'"))),
            "2: <attack> attribute id: character reference &#0; names a character XML forbids");
  EXPECT_NE(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='a&#x110000;'")))
                .find("&#x110000; names a character XML forbids"), std::string::npos);
  EXPECT_NE(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='a&#1;'")))
                .find("&#1; names a character XML forbids"), std::string::npos);
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("-0.9*s"), 6, "s>1 && s<2"))),
            "2: <attack> attribute spacing: '&& s<2' is neither a character reference nor one "
            "of &amp; &lt; &gt; &quot; &apos; (write & as &amp;)");
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='a&unknown;'"))),
            "2: <attack> attribute id: '&unknown;' is neither a character reference nor one of "
            "&amp; &lt; &gt; &quot; &apos; (write & as &amp;)");
  // Raw control characters (a NUL byte ends pugixml's strings).
  EXPECT_EQ(AttackError(AttackWith(std::string(a).replace(a.find("id='a'"), 6, std::string("id='a\0b'", 8)))),
            "2: control character 0x00 (XML allows only tab, line feed and carriage return)");
  EXPECT_EQ(AttackError("<attacks>\n\x01" + a + "\n</attacks>\n"),
            "2: control character 0x01 (XML allows only tab, line feed and carriage return)");
  // What XML allows still loads: predefined entities, references to characters, a comment
  // holding '&' after the root.
  const std::string ok = std::string(a).replace(a.find("-0.9*s"), 6, "s&gt;1 &amp;&amp; s&lt;2 ? -s : 0");
  EXPECT_EQ(AttackError(AttackWith(std::string(ok).replace(ok.find("id='a'"), 6, "id='&#x41;&#66;&quot;&apos;'"),
                                   "<!-- a & b -->\n")),
            "");
  TempDir dir("ok");
  WriteText(dir / "a.xml", AttackWith(std::string(a).replace(a.find("id='a'"), 6, "id='&#x41;&#66;'")));
  EXPECT_EQ(LoadAttacks(dir / "a.xml").attacks[0]->id(), "AB");
}

TEST(OwnFiles, SumoFilesStayTolerant) {
  // SUMO judges its own files: XmlFile::Load keeps reading what SUMO's parser would.
  TempDir dir("sumo");
  WriteText(dir / "r.xml", "<routes/>\n<routes/>\ntrailing &#0; text");
  EXPECT_NO_THROW(XmlFile::Load(dir / "r.xml"));
  EXPECT_THROW(XmlFile::LoadOwn(dir / "r.xml"), InvalidInput);
}

TEST(OwnFiles, ReadsAtMost64MiB) {
  // /dev/zero never ends: the read stops at the cap (it used to run into std::bad_alloc).
  try {
    LoadAttacks("/dev/zero");
    ADD_FAILURE() << "/dev/zero loaded";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "cannot read /dev/zero: larger than 64 MiB, more than an acc-attack "
                           "file ever holds (is it the right file?)");
  }
  TempDir dir("big");
  std::string big = "<attacks>\n" + std::string(kMaxOwnFileBytes, ' ') + "</attacks>\n";
  WriteText(dir / "a.xml", big);
  EXPECT_THROW(LoadAttacks(dir / "a.xml"), InvalidInput);
  big.erase(10, 100);  // 64 MiB minus 90 bytes: read
  WriteText(dir / "a.xml", big);
  EXPECT_EQ(LoadAttacks(dir / "a.xml").attacks.size(), 0u);
}

// Issue 19: every numeric attribute has a documented range; outside it the loader refuses
// with file:line, the value and the range instead of running something else.
// Issue 31: <safety ttc drac pet range/>, strict like the other elements; SUMO's SSM defaults.
TEST(ExperimentLoader, Safety) {
  TempDir dir("safety");
  std::string xml = WithLine(R"(<safety range="100"/>)");
  const std::string cfg = (PaperDir() / "paper.sumocfg").string();
  xml.replace(xml.find("@CFG@"), 5, cfg);
  WriteText(dir / "e.xml", xml);
  const Experiment exp = LoadExperiment(dir / "e.xml");
  ASSERT_TRUE(exp.safety.has_value());
  EXPECT_EQ(exp.safety->ttc_s, 3.0);  // SUMO's DEFAULT_THRESHOLD_TTC
  EXPECT_EQ(exp.safety->drac_mps2, 3.0);
  EXPECT_EQ(exp.safety->pet_s, 2.0);
  EXPECT_EQ(exp.safety->range_m, 100.0);
  EXPECT_FALSE(LoadExperiment(PaperDir() / "experiment.xml").safety.has_value());
  const std::vector<std::pair<std::string, std::string>> refused = {
      {R"(<safety ttc="0"/>)", "e.xml:7: <safety> ttc=0, expected > 0 and <= 100 [s]"},
      {R"(<safety drac="-1"/>)", "e.xml:7: <safety> drac=-1, expected > 0 and <= 20 [m/s^2]"},
      {R"(<safety pet="1e308"/>)", "e.xml:7: <safety> pet=1e+308, expected > 0 and <= 100 [s]"},
      {R"(<safety range="0"/>)", "e.xml:7: <safety> range=0, expected > 0 and <= 10000 [m]"},
      {R"(<safety ttc="nan"/>)", "e.xml:7: <safety> attribute ttc=\"nan\" is not a finite number"},
  };
  for (const auto& [line, expected] : refused) EXPECT_EQ(ExperimentError(WithLine(line)), expected);
  std::string e = ExperimentError(WithLine(R"(<safety mttc="3"/>)"));
  EXPECT_NE(e.find("e.xml:7: <safety> unknown attribute 'mttc'"), std::string::npos) << e;
  e = ExperimentError(WithLine("<safety/>\n<safety/>"));
  EXPECT_NE(e.find("e.xml:8: second <safety> element; only one is allowed"), std::string::npos) << e;
  e = ExperimentError(WithLine("<safety><x/></safety>"));
  EXPECT_NE(e.find("e.xml:7: unknown element <x> in <safety>"), std::string::npos) << e;
  // ssm: SUMO's SSM device on or off (absent: decided by the <acc> rules, docs/metrics.md).
  EXPECT_FALSE(exp.safety_ssm.has_value());
  for (const char* v : {"true", "false"}) {
    std::string x = WithLine(std::string("<safety ssm=\"") + v + "\"/>");
    x.replace(x.find("@CFG@"), 5, cfg);
    WriteText(dir / "s.xml", x);
    EXPECT_EQ(LoadExperiment(dir / "s.xml").safety_ssm, std::optional<bool>(v[0] == 't')) << v;
  }
  EXPECT_EQ(ExperimentError(WithLine(R"(<safety ssm="1"/>)")),
            "e.xml:7: <safety> ssm=\"1\": expected true or false");
}

TEST(ExperimentLoader, RefusesValuesOutsideTheirRanges) {
  const std::string g = kGood;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    return ExperimentError(std::string(g).replace(g.find(from), from.size(), to));
  };
  const std::vector<std::tuple<std::string, std::string, std::string>> replacements = {
      {"step-length=\"0.1\"", "step-length=\"1e308\"",
       "e.xml:2: <sumo> step-length=1e+308, expected >= 0.001 and <= 10 [s]"},
      {"step-length=\"0.1\"", "step-length=\"1e-320\"",
       "e.xml:2: <sumo> step-length=1e-320, expected >= 0.001 and <= 10 [s]"},
      {"end=\"200\"", "end=\"1e20\"", "e.xml:2: <sumo> end=1e+20, expected > 0 and <= 1e+09 [s]"},
      {"step-length=\"0.1\" end=\"200\"", "step-length=\"0.001\" end=\"2e6\"",
       "e.xml:2: <sumo> end=2e+06 s at step-length=0.001 s is 2e+09 steps; more than 1e9 "
       "steps is refused"},
      {"end=\"200\"", "end=\"200\" seed=\"4294967296\"",
       "e.xml:2: <sumo> seed=4294967296, expected an integer >= -2147483648 and <= 2147483647"},
      {"k1=\"0.02\"", "k1=\"1e308\"",
       "e.xml:3: <controller> OVRV: k1 = 1e+308, expected a finite number > 0 and <= 10 [1/s^2]"},
      {"tau=\"1.71\"", "tau=\"1e308\"",
       "e.xml:3: <controller> OVRV: tau = 1e+308, expected a finite number > 0 and <= 100 [s]"},
      {"model=\"OVRV\"", "model=\"OVRV\" decelMax=\"1e308\"",
       "e.xml:3: <controller> actuator: decelMax = 1e+308, expected a finite number > 0 and <= "
       "20 [m/s^2]"},
      {"model=\"OVRV\"", "model=\"OVRV\" sensorRange=\"1e308\"",
       "e.xml:3: <controller> sensorRange=1e+308, expected > 0 and <= 10000 [m]"},
      {"asvBegin=\"50\"", "asvBegin=\"-1\"",
       "e.xml:6: <metrics> asvBegin=-1, expected >= 0 and < 200 [s]"},
      {"referenceSpeed=\"21\"", "referenceSpeed=\"1e308\"",
       "e.xml:6: <metrics> referenceSpeed=1e+308, expected >= 0 and <= 100 [m/s]"},
      {"referenceSpeed=\"21\"", "referenceSpeed=\"-1\"",
       "e.xml:6: <metrics> referenceSpeed=-1, expected >= 0 and <= 100 [m/s]"},
  };
  for (const auto& [from, to, expected] : replacements) EXPECT_EQ(replaced(from, to), expected);
  const std::vector<std::pair<std::string, std::string>> lines = {
      {R"(<output period="1e19"/>)", "e.xml:7: <output> period=1e+19, expected >= 0 and <= 200 [s]"},
      {R"(<fuel speedMax="1e308"/>)",
       "e.xml:7: <fuel> fuel envelope speedMax=1e+308, expected a finite speed > 0 and <= 100 [m/s]"},
      {R"(<noise spacing="1e308"/>)",
       "e.xml:7: <noise> spacing=1e+308, expected a standard deviation >= 0 and <= 10 [m]"},
      {R"(<noise relativeSpeed="11"/>)",
       "e.xml:7: <noise> relativeSpeed=11, expected a standard deviation >= 0 and <= 10 [m/s]"},
      {R"(<detector id="c" type="consistency" threshold="8" window="1e308"/>)",
       "e.xml:7: detector 'c' window=1e+308, expected a finite number > 0 and <= 3600 [s]"},
      {R"(<detector id="r" type="rdc" threshold="0.5" window="1e308"/>)",
       "e.xml:7: detector 'r' window=1e+308, expected a finite number > 0 and <= 3600 [s]"},
      {R"(<detector id="k" type="kalman" threshold="50" window="1e308"/>)",
       "e.xml:7: detector 'k' window=1e+308, expected a finite number > 0 and <= 3600 [s]"},
      {R"(<detector id="k" type="kalman" falseAlarm="1e-9" window="1e308"/>)",
       "e.xml:7: <detector> window=1e+308 s is more than 100000 steps"},
      {R"(<detector id="c" type="consistency" threshold="-1"/>)",
       "e.xml:7: detector 'c' threshold=-1, expected a finite number >= 0 and <= 1e+09"},
      {R"(<detector id="c" type="consistency" threshold="8" sigma="1e308"/>)",
       "e.xml:7: detector 'c' sigma=1e+308, expected a finite number > 0 and <= 100 [m/s]"},
      {R"(<detector id="c" type="consistency" threshold="8" drift="1e308"/>)",
       "e.xml:7: detector 'c' drift=1e+308, expected a finite number >= 0 and <= 100 [sigma]"},
      {R"(<detector id="k" type="kalman" threshold="50" accelNoise="1e308"/>)",
       "e.xml:7: detector 'k' accelNoise=1e+308, expected a finite number > 0 and <= 20 [m/s^2]"},
      {R"(<detector id="k" type="kalman" threshold="50" sigmaSpacing="1e308"/>)",
       "e.xml:7: detector 'k' sigmaSpacing=1e+308, expected a finite number > 0 and <= 100 [m]"},
      {R"(<detector id="x" type="crosscheck" threshold="10" beaconNoise="1e308"/>)",
       "e.xml:7: detector 'x' beaconNoise=1e+308, expected a finite number >= 0 and <= 100 [m/s]"},
      {R"(<detector id="x" type="crosscheck" threshold="10" latency="1e308"/>)",
       "e.xml:7: detector 'x' latency=1e+308, expected a finite number >= 0 and <= 10 [s]"},
      {R"(<detector id="x" type="crosscheck" threshold="10" rate="1e308"/>)",
       "e.xml:7: detector 'x' rate=1e+308, expected a finite number > 0 and <= 100 [Hz]"},
  };
  for (const auto& [line, expected] : lines) EXPECT_EQ(ExperimentError(WithLine(line)), expected);
  // A detector id names a column and files: a line break in it is refused like a blank.
  EXPECT_EQ(ExperimentError(WithLine(R"(<detector id="d&#10;x" type="rdc" threshold="0.5"/>)")),
            "e.xml:7: <detector> id=\"d\nx\", expected a non-empty name without spaces, line "
            "breaks, dots, commas, quotes or slashes (it names the column alarm_<id> and the files "
            "roc_<id>.*)");
  // The ends of the ranges load.
  EXPECT_EQ(replaced("asvBegin=\"50\"", "asvBegin=\"0\""), "");
  EXPECT_EQ(replaced("referenceSpeed=\"21\"", "referenceSpeed=\"0\""), "");
  EXPECT_EQ(replaced("step-length=\"0.1\"", "step-length=\"0.001\""), "");
  EXPECT_EQ(ExperimentError(WithLine(R"(<output period="200"/>)")), "");
  EXPECT_EQ(ExperimentError(WithLine(R"(<noise spacing="10" relativeSpeed="10"/>)")), "");
  EXPECT_EQ(ExperimentError(WithLine(R"(<detector id="c" type="consistency" threshold="0" window="3600"/>)")), "");
  EXPECT_EQ(ExperimentError(WithLine(R"(<detector id="x" type="crosscheck" threshold="1e9" latency="10" rate="100"/>)")), "");
}

TEST(AttackLoader, RefusesValuesOutsideTheirRanges) {
  const std::string a = kAttackLine;
  const auto with = [&](const std::string& from, const std::string& to) {
    return AttackError(AttackWith(std::string(a).replace(a.find(from), from.size(), to)));
  };
  EXPECT_EQ(with("begin='50'", "begin='-1'"), "2: <attack> begin=-1, expected >= 0 and <= 1e+09 [s]");
  EXPECT_EQ(with("end='80'", "end='1e308'"), "2: <attack> end=1e+308, expected >= 0 and <= 1e+09 [s]");
  EXPECT_EQ(with("end='80'", "end='80' period='1e308'"),
            "2: <attack> period=1e+308, expected > 0 and <= 1e+09 [s]");
  EXPECT_EQ(with("begin='50' end='80'", "meanOn='1e308' meanOff='1'"),
            "2: <attack> meanOn=1e+308 meanOff=1: expected both >= 0.001 [s] (SUMO's time "
            "resolution) and <= 1e+09 [s]");
  EXPECT_EQ(with("begin='50' end='80'", "triggerSpacingBelow='1e308' duration='5'"),
            "2: <attack> triggerSpacingBelow=1e+308, expected >= 0 and <= 10000 [m]");
  EXPECT_EQ(with("begin='50' end='80'", "triggerSpeedBelow='1e308' duration='5'"),
            "2: <attack> triggerSpeedBelow=1e+308, expected >= 0 and <= 100 [m/s]");
  EXPECT_EQ(with("begin='50' end='80'", "triggerSpeedBelow='5' duration='1e308'"),
            "2: <attack> duration=1e+308, expected > 0 and <= 1e+09 [s]");
  EXPECT_EQ(with("vehicles='v2'", "count='1000000000000'"),
            "2: <attack> count=1000000000000, expected an integer >= 0 and <= 10000000");
  EXPECT_EQ(AttackError("<attacks spacingMin='-1'>\n" + a + "\n</attacks>"),
            "1: <attacks> spacingMin=-1, expected >= 0 and <= 10000 [m]");
  EXPECT_EQ(AttackError("<attacks relativeSpeedMax='1e308'>\n" + a + "\n</attacks>"),
            "1: <attacks> relativeSpeedMax=1e+308, expected >= -100 and <= 100 [m/s]");
  EXPECT_EQ(with("begin='50' end='80'", "begin='0' end='1e9'"), "");
}

}  // namespace
}  // namespace accattack

namespace accattack {
namespace {

// Issue 28, item 12: a table is finite at its knots, but "0:0 1e-300:-1e300" rises by -1e300
// over 1e-300 m (slope -inf): -inf at every s > 0, so a run perceived non-finite values at all
// 300 attacked steps while the expression form of the same attack was refused.
TEST(AttackLoader, RefusesTablesWhoseSlopeOrRangeIsNotFinite) {
  const auto table = [](const std::string& attr) {
    return AttackError("<attacks>\n<attack id='a' type='additive' " + attr +
                       " vehicles='v2' begin='50' end='80'/>\n</attacks>");
  };
  EXPECT_EQ(table("spacingTable='0:0 1e-300:-1e300'"),
            "2: <attack> spacingTable: the slope from knot 1 (0:0) to knot 2 (1e-300:-1e+300) is "
            "-inf, expected a finite number (the table would be NaN or infinite between them and "
            "beyond)");
  // A difference of two finite values can overflow too.
  EXPECT_NE(table("relativeSpeedTable='-1:-1e308 1:1e308'").find("relativeSpeedTable: the slope "
                                                                  "from knot 1"),
            std::string::npos);
  // A finite slope continued beyond the last knot overflows before s = 500 m: 1e306 * 499.
  EXPECT_EQ(table("spacingTable='0:0 1:1e306'"),
            "2: <attack> spacingTable: the table is inf at s = 500 (continued linearly beyond its "
            "end knots), expected finite over s in [0, 500]");
  EXPECT_EQ(table("relativeSpeedTable='0:0 1:-1e307'"),
            "2: <attack> relativeSpeedTable: the table is inf at dv = -50 (continued linearly "
            "beyond its end knots), expected finite over dv in [-50, 50]");
  // The expression form was already refused; tables with large but finite values still load.
  EXPECT_NE(table("spacing='-1e300/1e-300*s'").find("is NaN or infinite at every s"),
            std::string::npos);
  EXPECT_EQ(table("spacingTable='0:0 1e-3:-1e300'"), "");  // slope -1e303, -5e305 at 500 m
  EXPECT_EQ(table("spacingTable='0:0 50:-45 100:-105'"), "");
}

}  // namespace
}  // namespace accattack
