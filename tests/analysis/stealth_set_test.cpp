// Set membership of seed eq. 3.19 (C) and eq. 3.24 (D): the paper's cases and examples, and
// expressions built so that a naive check would miss their violation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>

#include "analysis/stealth_set.h"
#include "io/attack_loader.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::MakeAttack;

using testing::PaperDir;


StealthSetCheck CheckFile(const std::string& name) {
  const AttackSet set = LoadAttacks(PaperDir() / "attacks" / (name + ".xml"));
  EXPECT_EQ(set.attacks.size(), 1u);
  return CheckStealthSet(*set.attacks.front(), {});
}

const StealthViolation* Find(const StealthSetCheck& c, const std::string& fn,
                             StealthCondition cond) {
  for (const auto& v : c.violations) {
    if (v.function == fn && v.condition == cond) return &v;
  }
  return nullptr;
}

TEST(StealthSet, PaperCases1To3AreInC) {
  // Closed-form ranges of g' over the default domain (case comments / seed Example 2).
  const struct {
    const char* name;
    double lo, hi;
  } cases[] = {{"case1", -0.2, 0.0}, {"case2", -0.9, -0.1}, {"case3", -0.9, -0.9}};
  for (const auto& c : cases) {
    const StealthSetCheck r = CheckFile(c.name);
    EXPECT_EQ(r.set, "C");
    EXPECT_TRUE(r.in_set) << c.name << ": " << r.verdict;
    EXPECT_TRUE(r.violations.empty()) << c.name;
    EXPECT_EQ(r.verdict.rfind("stealthy: in C", 0), 0u) << r.verdict;
    for (const FunctionScan* s : {&r.g1, &r.g2}) {
      EXPECT_TRUE(s->present);
      // Sampled extremes lie inside the closed-form range and come close to its ends.
      EXPECT_GE(s->derivative_min, c.lo - 1e-9) << c.name;
      EXPECT_LE(s->derivative_max, c.hi + 1e-9) << c.name;
      EXPECT_NEAR(s->derivative_min, c.lo, 1e-4) << c.name;
      EXPECT_NEAR(s->derivative_max, c.hi, 1e-4) << c.name;
      EXPECT_EQ(s->undefined_samples, 0);
      EXPECT_EQ(s->untrusted_samples, 0);
    }
  }
}

TEST(StealthSet, Case4ViolatesRationalDrivingEverywhere) {
  const StealthSetCheck r = CheckFile("case4");
  EXPECT_FALSE(r.in_set);
  ASSERT_EQ(r.violations.size(), 2u) << r.verdict;
  for (const char* fn : {"g1", "g2"}) {
    const StealthViolation* v = Find(r, fn, StealthCondition::kRationalDriving);
    ASSERT_NE(v, nullptr) << fn << ": " << r.verdict;
    EXPECT_NEAR(v->derivative, -2.0, 1e-8);
    EXPECT_DOUBLE_EQ(v->bound, -1.0);
    EXPECT_TRUE(v->everywhere);
    EXPECT_EQ(v->violating_samples, v->samples);
    EXPECT_EQ(Find(r, fn, StealthCondition::kCollisionAvoidance), nullptr);
  }
  EXPECT_NE(r.verdict.find("irrational driving: g2' = -2 < -1 at every dv"), std::string::npos)
      << r.verdict;
}

TEST(StealthSet, Case5And6ViolateCollisionAvoidanceInG1AndRationalDrivingInG2) {
  const struct {
    const char* name;
    double g1_worst, g2_worst;  // worst g' over the domain, closed form
  } cases[] = {{"case5", 10.0, -5.0}, {"case6", 21.0, -21.0}};
  for (const auto& c : cases) {
    const StealthSetCheck r = CheckFile(c.name);
    EXPECT_FALSE(r.in_set);
    ASSERT_EQ(r.violations.size(), 2u) << c.name << ": " << r.verdict;
    const StealthViolation* v1 = Find(r, "g1", StealthCondition::kCollisionAvoidance);
    const StealthViolation* v2 = Find(r, "g2", StealthCondition::kRationalDriving);
    ASSERT_NE(v1, nullptr) << r.verdict;
    ASSERT_NE(v2, nullptr) << r.verdict;
    EXPECT_NEAR(v1->derivative, c.g1_worst, 1e-6) << c.name;
    EXPECT_NEAR(v2->derivative, c.g2_worst, 1e-6) << c.name;
    EXPECT_TRUE(v1->everywhere);
    EXPECT_TRUE(v2->everywhere);
    // The worst point is where the closed form says: cos(s) = 1 for case 6's sin(s) + 20 s.
    if (std::string(c.name) == "case6") {
      EXPECT_NEAR(std::cos(v1->at), 1.0, 1e-6) << v1->at;
      EXPECT_NEAR(std::cos(v2->at), -1.0, 1e-6) << v2->at;
    }
  }
  EXPECT_NE(CheckFile("case5").verdict.find("collision-prone: g1' = 10 > 0 at every s"),
            std::string::npos);
}

TEST(StealthSet, Example1LinearAttacksAreInCExactlyForRInMinusOneToZero) {
  // seed eq. 3.25-3.26 with r1, r2 in [-1, 0]; the ends are in C (relaxed eq. 3.18 -> 3.19).
  for (double r : {-1.0, -0.5, 0.0}) {
    const SensorAttack a =
        MakeAttack(AttackType::kAdditive, "r1*s", "r2*dv", {{"r1", r}, {"r2", r}});
    const StealthSetCheck c = CheckStealthSet(a, {});
    EXPECT_TRUE(c.in_set) << "r = " << r << ": " << c.verdict;
  }
  const StealthSetCheck below =
      CheckStealthSet(MakeAttack(AttackType::kAdditive, "-1.001*s", "-0.5*dv"), {});
  EXPECT_FALSE(below.in_set);
  ASSERT_NE(Find(below, "g1", StealthCondition::kRationalDriving), nullptr) << below.verdict;
  const StealthSetCheck above =
      CheckStealthSet(MakeAttack(AttackType::kAdditive, "-0.5*s", "0.001*dv"), {});
  EXPECT_FALSE(above.in_set);
  ASSERT_NE(Find(above, "g2", StealthCondition::kCollisionAvoidance), nullptr) << above.verdict;
}

TEST(StealthSet, Example2IsInC) {
  // seed eq. 3.27-3.28: g' = 0.4 cos(x) - 0.5 in [-0.9, -0.1].
  const StealthSetCheck c = CheckStealthSet(
      MakeAttack(AttackType::kAdditive, "0.4*sin(s) - 0.5*s", "0.4*sin(dv) - 0.5*dv"), {});
  EXPECT_TRUE(c.in_set) << c.verdict;
  EXPECT_NEAR(c.g2.derivative_min, -0.9, 1e-4);
  EXPECT_NEAR(c.g2.derivative_max, -0.1, 1e-4);
}

TEST(StealthSet, Example3MultiplicativeIsInDExactlyForZInZeroToOne) {
  // seed eq. 3.35: g1 = 1/s + z gives g1 + s g1' = z, in (0, 1] iff z in (0, 1].
  for (double z : {0.5, 1.0}) {
    const StealthSetCheck c =
        CheckStealthSet(MakeAttack(AttackType::kMultiplicative, "1/s + z", "", {{"z", z}}), {});
    EXPECT_EQ(c.set, "D");
    EXPECT_TRUE(c.in_set) << "z = " << z << ": " << c.verdict;
    EXPECT_NEAR(c.g1.quantity_min, z, 1e-8);
    EXPECT_NEAR(c.g1.quantity_max, z, 1e-8);
  }
  const struct {
    double z;
    StealthCondition violated;
  } outside[] = {{1.2, StealthCondition::kCollisionAvoidance},
                 {0.0, StealthCondition::kRationalDriving},
                 {-0.3, StealthCondition::kRationalDriving}};
  for (const auto& o : outside) {
    const StealthSetCheck c = CheckStealthSet(
        MakeAttack(AttackType::kMultiplicative, "1/s + z", "", {{"z", o.z}}), {});
    EXPECT_FALSE(c.in_set) << "z = " << o.z;
    ASSERT_EQ(c.violations.size(), 1u) << "z = " << o.z << ": " << c.verdict;
    EXPECT_EQ(c.violations[0].condition, o.violated) << "z = " << o.z;
    EXPECT_NEAR(c.violations[0].quantity, o.z, 1e-8);
    EXPECT_TRUE(c.violations[0].everywhere);
  }
}

TEST(StealthSet, NarrowBumpIsCaughtAtTheClosedFormWitness) {
  // g' = -0.5 + 24 (s - 100) exp(-((s - 100)/0.5)^2): in the band except on s in ~[99.3, 100.7].
  // Extremes at s = 100 -+ 0.5/sqrt(2): g' = -0.5 -+ 12 exp(-1/2)/sqrt(2).
  const SensorAttack a =
      MakeAttack(AttackType::kAdditive, "-0.5*s - 3*exp(-((s-100)/0.5)^2)", "-0.5*dv");
  const StealthSetCheck c = CheckStealthSet(a, {});
  EXPECT_FALSE(c.in_set);
  const double u = 0.5 / std::sqrt(2.0);
  const double amp = 12.0 * std::exp(-0.5) / std::sqrt(2.0);
  const StealthViolation* hi = Find(c, "g1", StealthCondition::kCollisionAvoidance);
  const StealthViolation* lo = Find(c, "g1", StealthCondition::kRationalDriving);
  ASSERT_NE(hi, nullptr) << c.verdict;
  ASSERT_NE(lo, nullptr) << c.verdict;
  EXPECT_NEAR(hi->at, 100.0 + u, 1e-3);
  EXPECT_NEAR(hi->derivative, -0.5 + amp, 1e-6);
  EXPECT_NEAR(lo->at, 100.0 - u, 1e-3);
  EXPECT_NEAR(lo->derivative, -0.5 - amp, 1e-6);
  EXPECT_FALSE(hi->everywhere);
  EXPECT_LT(hi->violating_samples, hi->samples / 50);
  EXPECT_TRUE(Find(c, "g2", StealthCondition::kCollisionAvoidance) == nullptr);
}

TEST(StealthSet, SpikeNarrowerThanTheSamplingIsCaughtByTheMeanSlope) {
  // 11 samples over [50, 150], 10 m apart; the step of height 10 at 104.3 has width ~0.01 m and
  // falls between samples, where every sampled g' is -0.5. Its rise makes g' reach ~ +500 > 0;
  // the mean slope over [100, 110] is -0.5 + 10/10 = +0.5 > 0.
  StealthCheckOptions opt;
  opt.domain.s_min = 50.0;
  opt.domain.s_max = 150.0;
  opt.samples = 11;
  const SensorAttack a = MakeAttack(
      AttackType::kAdditive, "-0.5*s + 5*(1 + tanh((s-104.3)/0.01))", "");
  const StealthSetCheck c = CheckStealthSet(a, opt);
  EXPECT_FALSE(c.in_set) << c.verdict;
  const StealthViolation* v = Find(c, "g1", StealthCondition::kCollisionAvoidance);
  ASSERT_NE(v, nullptr) << c.verdict;
  EXPECT_EQ(v->violating_samples, 0);
  EXPECT_NEAR(v->at, 104.3, 0.02);
  EXPECT_GT(v->derivative, 1.0);
}

TEST(StealthSet, JumpIsCollisionProneAndKinkInsideTheBandIsStealthy) {
  const StealthSetCheck jump =
      CheckStealthSet(MakeAttack(AttackType::kAdditive, "s < 100.01 ? -0.5*s : -0.5*s + 5", ""), {});
  const StealthViolation* v = Find(jump, "g1", StealthCondition::kCollisionAvoidance);
  ASSERT_NE(v, nullptr) << jump.verdict;
  EXPECT_NEAR(v->at, 100.01, 1e-6);
  EXPECT_GT(v->derivative, 1e3);
  // min of two lines of slope -0.2 and -0.5: not differentiable at s = 100, both sides in C.
  const StealthSetCheck kink =
      CheckStealthSet(MakeAttack(AttackType::kAdditive, "min(-0.2*s, -0.5*s + 30)", ""), {});
  EXPECT_TRUE(kink.in_set) << kink.verdict;
}

TEST(StealthSet, NonFiniteValuesAreReportedNotIgnored) {
  StealthCheckOptions opt;
  opt.domain.s_min = 50.0;
  opt.domain.s_max = 150.0;
  opt.samples = 101;  // s = 100 is a sample point
  const StealthSetCheck c =
      CheckStealthSet(MakeAttack(AttackType::kAdditive, "-0.5*s + 1/(s-100)", ""), opt);
  EXPECT_FALSE(c.in_set);
  const StealthViolation* v = Find(c, "g1", StealthCondition::kDefined);
  ASSERT_NE(v, nullptr) << c.verdict;
  EXPECT_DOUBLE_EQ(v->at, 100.0);
  EXPECT_EQ(v->violating_samples, 1);
  EXPECT_NE(c.verdict.find("undefined"), std::string::npos);
  // sqrt(s) has g' = 1/(2 sqrt(s)) > 0 everywhere: still a plain verdict, no NaN in it.
  const StealthSetCheck r = CheckStealthSet(MakeAttack(AttackType::kAdditive, "sqrt(s)", ""), {});
  EXPECT_FALSE(r.in_set);
  EXPECT_EQ(r.verdict.find("nan"), std::string::npos) << r.verdict;
}

TEST(StealthSet, EmptyDomainAndBadOptionsAreInvalidInput) {
  const SensorAttack a = MakeAttack(AttackType::kAdditive, "-0.5*s", "-0.5*dv");
  StealthCheckOptions opt;
  opt.domain.s_min = 250.0;
  opt.domain.s_max = 0.5;
  try {
    CheckStealthSet(a, opt);
    FAIL() << "empty domain accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("empty domain: s in [250, 0.5] m"), std::string::npos)
        << e.what();
  }
  opt = {};
  opt.domain.dv_min = 3.0;
  opt.domain.dv_max = 3.0;
  EXPECT_THROW(CheckStealthSet(a, opt), InvalidInput);
  opt = {};
  opt.samples = 2;
  EXPECT_THROW(CheckStealthSet(a, opt), InvalidInput);
  opt = {};
  opt.domain.s_max = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CheckStealthSet(a, opt), InvalidInput);
}

TEST(StealthSet, SweepOfExpressionsNeverGivesNaNVerdicts) {
  const char* exprs[] = {"0", "-s", "s", "1/s", "log(s)", "exp(-s)", "sin(100*s)",
                         "s^2", "-s + sin(s)", "abs(s-125) - s", "1/(s-125.0125)",
                         "sqrt(s-0.5)", "-0.999999*s", "-1.000001*s", "tanh(s)"};
  for (const char* e : exprs) {
    for (AttackType t : {AttackType::kAdditive, AttackType::kMultiplicative}) {
      const StealthSetCheck c = CheckStealthSet(MakeAttack(t, e, ""), {});
      EXPECT_FALSE(c.verdict.empty()) << e;
      EXPECT_EQ(c.verdict.find("nan"), std::string::npos) << e << ": " << c.verdict;
      EXPECT_EQ(c.in_set, c.violations.empty());
      for (const auto& v : c.violations) {
        EXPECT_TRUE(std::isfinite(v.at)) << e << ": " << v.verdict;
        if (v.condition == StealthCondition::kRationalDriving ||
            v.condition == StealthCondition::kCollisionAvoidance) {
          EXPECT_TRUE(std::isfinite(v.quantity)) << e << ": " << v.verdict;
        }
      }
    }
  }
}

TEST(StealthSet, BoundaryToleranceDecidesTheEdgeOfTheBand) {
  // g' = -1 - 1e-7 is within the default tolerance 1e-6 of -1 and counts as on the boundary;
  // with tolerance 0 it is outside.
  const SensorAttack a = MakeAttack(AttackType::kAdditive, "-(1 + 1e-7)*s", "");
  EXPECT_TRUE(CheckStealthSet(a, {}).in_set);
  StealthCheckOptions strict;
  strict.boundary_tolerance = 0.0;
  EXPECT_FALSE(CheckStealthSet(a, strict).in_set);
}

}  // namespace
}  // namespace accattack
