// Study files: strict loading, grid expansion, in-memory rewriting of the experiment (issue 7).
#include <gtest/gtest.h>

#include <fstream>

#include "study/study.h"
#include "study_test_util.h"
#include "util/error.h"

namespace accattack::test {
namespace {

namespace fs = std::filesystem;

fs::path WriteStudy(const std::string& name, const std::string& body) {
  const fs::path p = StudyData("") / (".tmp-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << body;
  return p;
}

std::string LoadError(const fs::path& p) {
  try {
    LoadStudy(p);
  } catch (const InvalidInput& e) {
    fs::remove(p);
    return e.what();
  }
  fs::remove(p);
  return "";
}

constexpr const char* kHead =
    "<study experiment=\"../../../scenarios/paper/experiment.xml\" "
    "attacks=\"../../../scenarios/paper/study_linear_attacks.xml\">\n";

TEST(StudyLoader, ExpandsTheGridLastDimensionFastest) {
  const Study st = LoadStudy(StudyData("grid.xml"));
  ASSERT_EQ(st.parameters.size(), 2u);
  EXPECT_EQ(st.RunCount(), 12);
  EXPECT_EQ(st.parameters[1].values, (std::vector<double>{-0.9, -0.45, 0.0}));
  EXPECT_EQ(st.parameters[1].lo, -0.9);
  EXPECT_EQ(st.parameters[1].hi, 0.0);
  const auto pts = ExpandStudy(st);
  ASSERT_EQ(pts.size(), 12u);
  EXPECT_EQ(pts[0].parameters, (std::vector<double>{-0.9, -0.9}));
  EXPECT_EQ(pts[1].parameters, (std::vector<double>{-0.9, -0.45}));
  EXPECT_EQ(pts[3].parameters, (std::vector<double>{-0.6, -0.9}));
  EXPECT_EQ(pts[11].parameters, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(st.engine.kind, EngineKind::kOde);
}

// <synthesize> (issue 21): read strictly, every error with the element's file:line.
TEST(StudyLoader, SynthesizeIsReadStrictly) {
  const std::string detect =
      "<study experiment=\"../../../scenarios/paper/experiment_detect.xml\" "
      "attacks=\"../../../scenarios/paper/study_linear_attacks.xml\">\n"
      "  <parameter name=\"r1\" from=\"-1\" to=\"0\" count=\"2\"/>\n"
      "  <parameter name=\"r2\" from=\"-1\" to=\"0\" count=\"2\"/>\n";
  const auto error = [&](const std::string& name, const std::string& synth) {
    return LoadError(WriteStudy(name, detect + synth + "</study>\n"));
  };
  // A good one loads: evade="all" expands to the experiment's four detectors.
  {
    const fs::path p = WriteStudy("ok.xml", detect +
                                                "  <synthesize margin=\"0.2\" starts=\"2\">\n"
                                                "    <trainingSeeds from=\"1\" count=\"3\"/>\n"
                                                "    <heldOutSeeds values=\"7 8\"/>\n"
                                                "    <target id=\"a\" evade=\"all\"/>\n"
                                                "    <target id=\"b\" evade=\"kalman\" falseAlarmRate=\"0.1\" best=\"true\"/>\n"
                                                "  </synthesize>\n</study>\n");
    const Study st = LoadStudy(p);
    fs::remove(p);
    ASSERT_TRUE(st.synthesis.has_value());
    EXPECT_EQ(st.synthesis->training_seeds, (std::vector<long>{1, 2, 3}));
    EXPECT_EQ(st.synthesis->held_out_seeds, (std::vector<long>{7, 8}));
    EXPECT_EQ(st.synthesis->targets[0].evade, (std::vector<std::string>{"consistency", "kalman", "rdc", "crosscheck"}));
    EXPECT_EQ(st.synthesis->BestTarget().id, "b");
    EXPECT_EQ(st.synthesis->margin, 0.2);
  }
  const std::string t = "    <target id=\"a\" evade=\"kalman\"/>\n";
  EXPECT_NE(error("s1.xml", "  <synthesize budget=\"3\">\n" + t + "  </synthesize>\n").find(":4: <synthesize> unknown attribute 'budget'"), std::string::npos);
  EXPECT_NE(error("s2.xml", "  <synthesize objective=\"speed\">\n" + t + "  </synthesize>\n")
                .find("expected asv, fuel, throughput, timeLoss, ttc, tet or brakeCollision"),
            std::string::npos);
  // The whole message: file:line, the element, the value and the violated range.
  EXPECT_NE(error("s3.xml", "  <synthesize margin=\"1\">\n" + t + "  </synthesize>\n")
                .find("s3.xml:4: <synthesize> margin=1, expected >= 0 and < 1"),
            std::string::npos);
  EXPECT_NE(error("s4.xml", "  <synthesize>\n    <trainingSeeds values=\"1 2\"/>\n    <heldOutSeeds values=\"2 3\"/>\n" + t +
                                "  </synthesize>\n")
                .find("noise seed 2 is also a training seed"),
            std::string::npos);
  EXPECT_NE(error("s5.xml", "  <synthesize>\n    <target id=\"a\" evade=\"radar\"/>\n  </synthesize>\n")
                .find("evade names detector 'radar', which the experiment"),
            std::string::npos);
  EXPECT_NE(error("s6.xml", "  <synthesize>\n" + t + t + "  </synthesize>\n").find("duplicate target id 'a'"),
            std::string::npos);
  EXPECT_NE(error("s7.xml", "  <synthesize/>\n").find("needs at least one <target"), std::string::npos);
  EXPECT_NE(error("s8.xml", "  <synthesize starts=\"2\" global=\"GN_DIRECT_L\">\n" + t + "  </synthesize>\n")
                .find("deterministic"),
            std::string::npos);
  EXPECT_NE(error("s9.xml", "  <synthesize>\n    <target id=\"a\" evade=\"kalman\" falseAlarmRate=\"0.1\"/>\n  </synthesize>\n")
                .find("falseAlarmRate needs <trainingSeeds>"),
            std::string::npos);
  EXPECT_NE(error("s10.xml", "  <synthesize>\n" + t + "    <detector/>\n  </synthesize>\n")
                .find("s10.xml:6: unknown element <detector> in <synthesize> (allowed: <trainingSeeds>, "
                      "<heldOutSeeds>, <target>)"),
            std::string::npos);
}

TEST(StudyLoader, LinspaceEndsAreExact) {
  const Study st = LoadStudy(fs::path(ACC_ATTACK_SOURCE_DIR) / "scenarios/paper/study_linear.xml");
  ASSERT_EQ(st.parameters[0].values.size(), 11u);
  EXPECT_EQ(st.parameters[0].values.front(), -1.0);
  EXPECT_EQ(st.parameters[0].values.back(), 0.0);
  EXPECT_EQ(st.RunCount(), 121);
}

TEST(StudyLoader, RewritesPenetrationAttackedShareAndSeedInMemory) {
  const fs::path file = fs::path(ACC_ATTACK_SOURCE_DIR) / "scenarios/paper/study_sumo.xml";
  const std::string before = ReadText(fs::path(ACC_ATTACK_SOURCE_DIR) / "scenarios/paper/study_sumo_experiment.xml");
  const Study st = LoadStudy(file);
  EXPECT_EQ(st.RunCount(), 16);
  const auto pts = ExpandStudy(st);
  const StudyPoint& p = pts.back();
  ASSERT_TRUE(p.penetration && p.attacked_share && p.seed);
  const Experiment exp = BuildExperiment(st, p);
  EXPECT_EQ(exp.seed, 2);
  bool share_rule = false;
  for (const auto& a : exp.acc) {
    if (a.share) {
      EXPECT_EQ(*a.share, 0.6);
      share_rule = true;
    }
  }
  EXPECT_TRUE(share_rule);
  ASSERT_EQ(exp.attacks.attacks.size(), 1u);
  EXPECT_EQ(std::get<ShareTargets>(exp.attacks.attacks[0]->targets()).share, 1.0);
  // r1 = -0.5 reached the expression: g1(10) = -5.
  EXPECT_DOUBLE_EQ((*exp.attacks.attacks[0]->g1())(10.0), -5.0);
  EXPECT_EQ(before, ReadText(fs::path(ACC_ATTACK_SOURCE_DIR) / "scenarios/paper/study_sumo_experiment.xml"));
}

TEST(StudyLoader, RejectsUnknownAttributesWithFileAndLine) {
  const std::string e = LoadError(WriteStudy("a.xml", std::string(kHead) +
                                                         "  <parameter name=\"r1\" values=\"0\" step=\"1\"/>\n"
                                                         "  <parameter name=\"r2\" values=\"0\"/>\n</study>\n"));
  EXPECT_NE(e.find(":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("step"), std::string::npos) << e;
}

TEST(StudyLoader, RejectsBadGrids) {
  EXPECT_NE(LoadError(WriteStudy("b.xml", std::string(kHead) + "  <parameter name=\"r1\" values=\"0\"/>\n"
                                                                "  <parameter name=\"r1\" values=\"0\"/>\n</study>\n"))
                .find("duplicate parameter"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("c.xml", std::string(kHead) + "  <parameter name=\"s\" values=\"0\"/>\n</study>\n"))
                .find("other than s, dv, v, tau and t"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("d.xml", std::string(kHead) +
                                              "  <parameter name=\"r1\" from=\"0\" to=\"1\"/>\n"
                                              "  <parameter name=\"r2\" values=\"0\"/>\n</study>\n"))
                .find("count"),
            std::string::npos);
  // r2 is used by the attack expressions but not defined by the study.
  EXPECT_NE(LoadError(WriteStudy("e.xml", std::string(kHead) + "  <parameter name=\"r1\" values=\"0\"/>\n</study>\n"))
                .find("first grid point"),
            std::string::npos);
  // Penetration needs an <acc share> rule; the paper experiment names v2.
  EXPECT_NE(LoadError(WriteStudy("f.xml", std::string(kHead) +
                                              "  <parameter name=\"r1\" values=\"0\"/>\n"
                                              "  <parameter name=\"r2\" values=\"0\"/>\n"
                                              "  <penetration values=\"0.5\"/>\n</study>\n"))
                .find("no <acc share=...> rule"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("g.xml", std::string(kHead) +
                                              "  <parameter name=\"r1\" values=\"0\"/>\n"
                                              "  <parameter name=\"r2\" values=\"0\"/>\n"
                                              "  <engine name=\"sumo\" integrator=\"rk4\"/>\n</study>\n"))
                .find("apply to name=\"ode\" only"),
            std::string::npos);
}

// Issue 30: <engine name> and integrator are parsed once into EngineKind and Integrator, with the
// refusals of before (regression pins: the messages of main at 0272c95).
TEST(StudyLoader, EngineAndIntegratorAreParsedIntoTheirEnums) {
  const std::string params = "  <parameter name=\"r1\" values=\"0\"/>\n  <parameter name=\"r2\" values=\"0\"/>\n";
  const auto load = [&](const std::string& name, const std::string& engine) {
    return WriteStudy(name, std::string(kHead) + params + "  <engine " + engine + "/>\n</study>\n");
  };
  const auto error = [&](const std::string& name, const std::string& engine) {
    const std::string e = LoadError(load(name, engine));
    const size_t colon = e.find(name + ":");
    return colon == std::string::npos ? e : e.substr(colon);
  };
  EXPECT_EQ(error("k1.xml", "name=\"carla\""), "k1.xml:4: <engine> name=\"carla\": expected sumo, traci or ode");
  EXPECT_EQ(error("k2.xml", "name=\"SUMO\""), "k2.xml:4: <engine> name=\"SUMO\": expected sumo, traci or ode");
  EXPECT_EQ(error("k3.xml", "name=\"ode\" integrator=\"rk45\""),
            "k3.xml:4: <engine> integrator=\"rk45\": expected euler, rk4 or dopri5");
  const std::pair<const char*, EngineKind> kinds[] = {
      {"sumo", EngineKind::kSumo}, {"traci", EngineKind::kTraci}, {"ode", EngineKind::kOde}};
  const auto load_and_remove = [&](const std::string& name, const std::string& engine) {
    const fs::path p = load(name, engine);
    const Study st = LoadStudy(p);
    fs::remove(p);
    return st;
  };
  for (const auto& [name, kind] : kinds) {
    const Study st = load_and_remove(std::string("k-") + name + ".xml", std::string("name=\"") + name + "\"");
    EXPECT_EQ(st.engine.kind, kind) << name;
    EXPECT_EQ(EngineArgsOf(st.engine).engine, kind) << name;
    EXPECT_STREQ(ToString(kind), name);
  }
  const Study rk4 = load_and_remove("k-rk4.xml", "name=\"ode\" integrator=\"rk4\"");
  ASSERT_TRUE(rk4.engine.integrator.has_value());
  EXPECT_EQ(*rk4.engine.integrator, Integrator::kRk4);
  EXPECT_EQ(EngineArgsOf(rk4.engine).integrator, Integrator::kRk4);
}

// <mitigationActions> (issue 22): one run per action, after the attack files in the order;
// "none" drops the experiment's <mitigation>; it needs one.
TEST(StudyLoader, MitigationActionsRewriteTheActionInMemory) {
  const std::string head = "<study experiment=\"../../../scenarios/paper/experiment_mitigate.xml\">\n";
  const fs::path file = WriteStudy("m.xml", head +
                                   "  <attackFiles values=\"../../../scenarios/paper/attacks/baseline.xml "
                                   "../../../scenarios/paper/attacks/case5.xml\"/>\n"
                                   "  <mitigationActions values=\"none takeover brake\"/>\n"
                                   "  <noiseSeeds values=\"1 2\"/>\n</study>\n");
  const Study st = LoadStudy(file);
  fs::remove(file);
  EXPECT_TRUE(st.mitigation);
  ASSERT_EQ(st.RunCount(), 12);
  const auto points = ExpandStudy(st);
  EXPECT_EQ(*points[0].mitigation_action, 0u);
  EXPECT_EQ(*points[1].noise_seed, 2);
  EXPECT_EQ(*points[2].mitigation_action, 1u);
  EXPECT_EQ(*points[6].attack_file, 1u);
  EXPECT_FALSE(BuildExperiment(st, points[0]).mitigation.has_value());
  EXPECT_EQ(BuildExperiment(st, points[2]).mitigation->action, FallbackKind::kTakeover);
  EXPECT_EQ(BuildExperiment(st, points[4]).mitigation->action, FallbackKind::kBrake);
  EXPECT_NE(DescribeGrid(st).find("mitigation=brake"), std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("m2.xml", head + "  <mitigationActions values=\"none stop\"/>\n</study>\n"))
                .find("expected takeover, conservative, fusion or brake or none"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("m3.xml", head + "  <mitigationActions values=\"brake brake\"/>\n</study>\n"))
                .find("'brake' is listed twice"),
            std::string::npos);
  EXPECT_NE(LoadError(WriteStudy("m4.xml", std::string(kHead) + "  <parameter name=\"r1\" values=\"0\"/>\n"
                                               "  <parameter name=\"r2\" values=\"0\"/>\n"
                                               "  <mitigationActions values=\"brake\"/>\n</study>\n"))
                .find("has no <mitigation>"),
            std::string::npos);
}

// Hostile pass: an empty <attackFiles> said "names no vehicle"; a file listed twice ran (and
// counted in ROC curves and means) the same runs twice, where <mitigationActions> refuses it.
TEST(StudyLoader, AttackFileListsThatAreEmptyOrRepeatAFileAreRefused) {
  const std::string head = "<study experiment=\"../../../scenarios/paper/experiment.xml\">\n";
  const std::string empty = LoadError(WriteStudy("af1.xml", head + "  <attackFiles values=\" \"/>\n</study>\n"));
  EXPECT_NE(empty.find("af1.xml:2: <attackFiles> values=\"\" lists no attack file"), std::string::npos) << empty;
  const std::string twice = LoadError(WriteStudy(
      "af2.xml", head + "  <attackFiles values=\"../../../scenarios/paper/attacks/case3.xml "
                        "../../../scenarios/paper/attacks/../attacks/case3.xml\"/>\n</study>\n"));
  EXPECT_NE(twice.find("af2.xml:2: <attackFiles> values: '../../../scenarios/paper/attacks/../attacks/case3.xml' "
                       "is listed twice"),
            std::string::npos)
      << twice;
}

// Issue 28 item 19: an empty action list says so (not "names no vehicle"); a grid whose span
// overflows a double is refused with file:line (it gave the grid point r1=nan).
TEST(StudyLoader, EmptyActionListsAndOverflowingGridsAreRefusedClearly) {
  const std::string head = "<study experiment=\"../../../scenarios/paper/experiment_mitigate.xml\">\n";
  const fs::path empty = WriteStudy("m5.xml", head + "  <mitigationActions values=\"\"/>\n</study>\n");
  const std::string where = empty.string() + ":2: <mitigationActions> ";
  std::string e = LoadError(empty);
  EXPECT_EQ(e.rfind(where + "values=\"\" lists no action, expected one or more of none, takeover", 0), 0u) << e;
  EXPECT_EQ(e.find("vehicle"), std::string::npos) << e;
  const fs::path grid = WriteStudy("g2.xml", std::string(kHead) +
                                                 "  <parameter name=\"r1\" from=\"-1e308\" to=\"1e308\" count=\"3\"/>\n"
                                                 "  <parameter name=\"r2\" values=\"0\"/>\n</study>\n");
  const std::string grid_where = grid.string() + ":2: <parameter> ";
  e = LoadError(grid);
  EXPECT_EQ(e.rfind(grid_where + "from=-1e+308 to=1e+308: the span to - from overflows a double", 0), 0u) << e;
  // The widest span that fits is a grid of finite points, ends exact.
  const fs::path wide = WriteStudy("g3.xml", std::string(kHead) +
                                                 "  <parameter name=\"r1\" from=\"-8e307\" to=\"8e307\" count=\"3\"/>\n"
                                                 "  <parameter name=\"r2\" values=\"0\"/>\n</study>\n");
  const Study st = LoadStudy(wide);
  fs::remove(wide);
  ASSERT_EQ(st.parameters[0].values.size(), 3u);
  EXPECT_EQ(st.parameters[0].values[0], -8e307);
  EXPECT_EQ(st.parameters[0].values[1], 0.0);
  EXPECT_EQ(st.parameters[0].values[2], 8e307);
}

// Issue 19: a study file is read as strictly as the experiment and attack files, and its
// numbers have ranges: SUMO seeds are 32-bit, the ODE step lies within the run.
TEST(StudyLoader, RefusesWhatIsNotUtf8OrNotXmlOrOutOfRange) {
  const std::string params = "  <parameter name=\"r1\" values=\"0\"/>\n  <parameter name=\"r2\" values=\"0\"/>\n";
  const auto error = [&](const std::string& name, const std::string& body) {
    const std::string e = LoadError(WriteStudy(name, body));
    const size_t colon = e.find(name + ":");
    return colon == std::string::npos ? e : e.substr(colon);
  };
  EXPECT_EQ(error("u.xml", std::string(kHead) + "  <parameter name=\"r\xe9\" values=\"0\"/>\n</study>\n"),
            "u.xml:2: byte 0xE9 is not UTF-8 (acc-attack reads its own files as UTF-8 only: save "
                "the file as UTF-8)");
  EXPECT_EQ(error("r.xml", std::string(kHead) + params + "</study>\n<study/>\n"),
            "r.xml:5: second root element <study> after <study> (an XML file has one root element)");
  EXPECT_EQ(error("s.xml", std::string(kHead) + params + "  <seeds values=\"1 4294967296\"/>\n</study>\n"),
            "s.xml:4: <seeds> values: 4294967296, expected an integer >= -2147483648 and <= 2147483647");
  EXPECT_EQ(error("t.xml", std::string(kHead) + params + "  <seeds from=\"2147483647\" count=\"2\"/>\n</study>\n"),
            "t.xml:4: <seeds> from=2147483647 count=2: the last seed is beyond 2147483647 "
                "(expected an integer >= -2147483648 and <= 2147483647)");
  EXPECT_NE(error("v.xml", std::string(kHead) + params +
                               "  <noiseSeeds from=\"9223372036854775807\" count=\"2\"/>\n</study>\n")
                .find("v.xml:4: <noiseSeeds> from=9223372036854775807 count=2: the last seed is beyond"),
            std::string::npos);
  EXPECT_EQ(error("w.xml", std::string(kHead) + params + "  <engine name=\"ode\" dt=\"1e308\"/>\n</study>\n"),
            "w.xml:4: <engine> dt=1e+308, expected >= 1e-06 and <= 200 [s] (the run's end is 200 s, "
                "at most 1e9 samples)");
  EXPECT_NE(error("x.xml", std::string(kHead) + params + "  <engine name=\"ode\" dt=\"1e-320\"/>\n</study>\n")
                .find("x.xml:4: <engine> dt=1e-320, expected >= 1e-06"),
            std::string::npos);
  EXPECT_EQ(error("y.xml", std::string(kHead) + params + "  <engine name=\"ode\" rtol=\"1e-6\"/>\n</study>\n"),
            "y.xml:4: <engine> --rtol 1e-06: only --integrator dopri5 has a tolerance (euler has a "
                "fixed step)");
  EXPECT_EQ(error("z.xml", std::string(kHead) + params + "  <engine name=\"ode\" dt=\"0.05\"/>\n</study>\n"), "");
}

}  // namespace
}  // namespace accattack::test
