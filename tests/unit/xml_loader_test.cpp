#include <gtest/gtest.h>

#include "io/attack_loader.h"
#include "io/experiment.h"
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
            "<acc>, <profile>, <attacks>, <metrics>, <output>, <fuel>, <noise>, <detector>)");
  std::string e = ExperimentError(std::string(g).replace(g.find("k1="), 3, "kk="));
  EXPECT_NE(e.find("e.xml:3: <controller> unknown attribute 'kk'"), std::string::npos) << e;
  e = ExperimentError(std::string(g).replace(g.find("k2=\"0.13\""), 9, "k2=\"-1\""));
  EXPECT_NE(e.find("e.xml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("k2 = -1"), std::string::npos) << e;
  e = ExperimentError(std::string(g).replace(g.find("model=\"OVRV\""), 12, "model=\"PID\""));
  EXPECT_NE(e.find("model=\"PID\": expected OVRV or IDM"), std::string::npos) << e;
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
  EXPECT_NE(e.find("type=\"cusum\", expected consistency, kalman, rdc or crosscheck"),
            std::string::npos) << e;
  e = ExperimentError(WithLine(R"(<detector id="c" type="consistency" threshold="5" sigma="0"/>)"));
  EXPECT_NE(e.find("e.xml:7: detector 'c' sigma=0, expected a finite number > 0"), std::string::npos) << e;
  e = ExperimentError(WithLine("<detector id=\"c\" type=\"rdc\" threshold=\"0.5\"/>\n"
                               "<detector id=\"c\" type=\"rdc\" threshold=\"0.5\"/>"));
  EXPECT_NE(e.find("e.xml:8: <detector> duplicate detector id 'c'"), std::string::npos) << e;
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

}  // namespace
}  // namespace accattack
