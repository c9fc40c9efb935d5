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
  EXPECT_EQ(st.engine.name, "ode");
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
    if (a.share >= 0.0) {
      EXPECT_EQ(a.share, 0.6);
      share_rule = true;
    }
  }
  EXPECT_TRUE(share_rule);
  ASSERT_EQ(exp.attacks.attacks.size(), 1u);
  EXPECT_EQ(exp.attacks.attacks[0]->targets().share, 1.0);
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
                .find("other than s, dv and t"),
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

}  // namespace
}  // namespace accattack::test
