// RDC partials of the attacked law (seed eq. 3.8-3.10, 3.21-3.22) against plain finite
// differences of the law itself, and the equilibrium shift against closed forms.
#include <gtest/gtest.h>

#include "test_util.h"

#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "analysis/linearization.h"
#include "attack/sensor_attack.h"
#include "model/car_following.h"
#include "util/error.h"
#include "model/laws/expression_law.h"
#include "model/laws/idm_law.h"
#include "model/laws/linear_law.h"
#include "model/laws/ovrv_law.h"
#include "model/laws/sumo_acc_law.h"
#include "model/laws/sumo_cacc_law.h"

namespace accattack {
namespace {

using testing::MakeAttack;


// The attacked acceleration F(s, dv, v) exactly as a run computes it: falsify, then the law.
double F(const CarFollowingLaw& law, const SensorAttack& a, double s, double dv, double v) {
  return law.Accel(a.Falsify(0.5, {s, dv, v, true}));
}

// Plain 4th-order central differences, independent of the Ridders code under test.
RdcPartials FiniteDifferences(const CarFollowingLaw& law, const SensorAttack& a, double s,
                              double dv, double v) {
  const double h = 1e-3;
  const auto d = [&](auto f) {
    return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h);
  };
  return {d([&](double e) { return F(law, a, s + e, dv, v); }),
          d([&](double e) { return F(law, a, s, dv + e, v); }),
          d([&](double e) { return F(law, a, s, dv, v + e); })};
}

TEST(RdcPartials, AttackedOvrvMatchesFiniteDifferencesAndTheClosedForms) {
  const OvrvParams p;  // seed Table 2
  const OvrvLaw law(p);
  const SensorAttack add =
      MakeAttack(AttackType::kAdditive, "0.4*sin(s) - 0.5*s", "0.4*sin(dv) - 0.5*dv");
  const SensorAttack mul = MakeAttack(AttackType::kMultiplicative, "1/s + 0.7", "0.8 + 0.1*sin(dv)");
  for (const auto& [s, dv, v] : {std::tuple{57.42, 0.0, 21.0}, {30.0, -2.5, 18.0}, {120.0, 3.0, 25.0}}) {
    const AttackedPartials pa = AttackedLawPartials(law, &add, {s, dv, v, true});
    ASSERT_TRUE(pa.trusted);
    const RdcPartials fd = FiniteDifferences(law, add, s, dv, v);
    EXPECT_NEAR(pa.partials.f_s, fd.f_s, 1e-9);
    EXPECT_NEAR(pa.partials.f_dv, fd.f_dv, 1e-9);
    EXPECT_NEAR(pa.partials.f_v, fd.f_v, 1e-9);
    // eq. 3.9-3.10: k1 (1 + g1'), k2 (1 + g2'), -k1 tau.
    EXPECT_NEAR(pa.partials.f_s, p.k1 * (1.0 + 0.4 * std::cos(s) - 0.5), 1e-12);
    EXPECT_NEAR(pa.partials.f_dv, p.k2 * (1.0 + 0.4 * std::cos(dv) - 0.5), 1e-12);
    EXPECT_DOUBLE_EQ(pa.partials.f_v, -p.k1 * p.tau);

    const AttackedPartials pm = AttackedLawPartials(law, &mul, {s, dv, v, true});
    ASSERT_TRUE(pm.trusted);
    const RdcPartials fm = FiniteDifferences(law, mul, s, dv, v);
    EXPECT_NEAR(pm.partials.f_s, fm.f_s, 1e-9);
    EXPECT_NEAR(pm.partials.f_dv, fm.f_dv, 1e-9);
    EXPECT_NEAR(pm.partials.f_v, fm.f_v, 1e-9);
    // eq. 3.21-3.22: k1 (g1 + s g1') = k1 z for g1 = 1/s + z.
    EXPECT_NEAR(pm.partials.f_s, p.k1 * 0.7, 1e-12);
    EXPECT_NEAR(pm.partials.f_dv, p.k2 * (0.8 + 0.1 * std::sin(dv) + dv * 0.1 * std::cos(dv)),
                1e-12);
  }
}

TEST(RdcPartials, IdmMatchesFiniteDifferencesOnBothBranchesOfTheMax) {
  const IdmParams p;  // seed Table 1
  const IdmLaw law(p);
  const SensorAttack none = MakeAttack(AttackType::kAdditive, "0*s", "");
  // dv = 0, 4 (approaching is dv < 0), and a state with v T - v dv / (2 sqrt(ab)) < 0.
  for (const auto& [s, dv, v] : {std::tuple{38.43, 0.0, 21.0}, {20.0, -3.0, 15.0}, {25.0, 4.0, 10.0},
                                  {10.0, 20.0, 5.0}}) {
    const RdcPartials an = IdmPartials({s, dv, v, true}, p);
    const RdcPartials fd = FiniteDifferences(law, none, s, dv, v);
    EXPECT_NEAR(an.f_s, fd.f_s, 1e-8) << s << " " << dv << " " << v;
    EXPECT_NEAR(an.f_dv, fd.f_dv, 1e-8) << s << " " << dv << " " << v;
    EXPECT_NEAR(an.f_v, fd.f_v, 1e-8) << s << " " << dv << " " << v;
  }
  EXPECT_TRUE(IdmPartials({38.43, 0.0, 21.0, true}, p).SatisfiesRdc());
}

TEST(Equilibrium, AdditiveLinearAttackShiftsToTheClosedForm) {
  const OvrvParams p;
  const OvrvLaw law(p);
  const double v = 21.0;
  const double nominal = p.eta + p.tau * v;  // 57.42 m
  for (double r : {0.0, -0.5, -0.8}) {
    const SensorAttack a = MakeAttack(AttackType::kAdditive, "r*s", "r*dv", {{"r", r}});
    const AttackedEquilibrium eq = FindAttackedEquilibrium(law, &a, v, 0.5, 400.0, 10001);
    ASSERT_TRUE(eq.exists) << r;
    ASSERT_EQ(eq.roots.size(), 1u);
    EXPECT_NEAR(eq.spacing, nominal / (1.0 + r), 1e-9) << r;  // s (1 + r) = eta + tau v
    EXPECT_NEAR(eq.nominal_spacing, nominal, 1e-12);
    EXPECT_NEAR(eq.perceived_spacing, nominal, 1e-9);
  }
  // Case 3 (r = -0.9): the root 574.2 m lies outside [0.5, 250]: reported as none.
  const SensorAttack c3 = MakeAttack(AttackType::kAdditive, "-0.9*s", "-0.9*dv");
  const AttackedEquilibrium none = FindAttackedEquilibrium(law, &c3, v, 0.5, 250.0, 10001);
  EXPECT_FALSE(none.exists);
  EXPECT_TRUE(std::isnan(none.spacing));
  EXPECT_NE(none.note.find("no equilibrium spacing in s [0.5, 250] m"), std::string::npos)
      << none.note;
  EXPECT_NE(none.note.find("near s = 574.2 m"), std::string::npos) << none.note;
  // g1' = -1: the perceived spacing is 0 whatever s is, so there is no equilibrium at all.
  const SensorAttack blind = MakeAttack(AttackType::kAdditive, "-s", "");
  EXPECT_FALSE(FindAttackedEquilibrium(law, &blind, v, 0.5, 250.0, 1001).exists);
}

TEST(Equilibrium, MultiplicativeAndRelativeSpeedOffsetMoveItToo) {
  const OvrvParams p;
  const OvrvLaw law(p);
  const double v = 21.0;
  const double target = p.eta + p.tau * v;
  // s (1/s + z) = 1 + z s = eta + tau v.
  const SensorAttack m = MakeAttack(AttackType::kMultiplicative, "1/s + 0.5", "");
  const AttackedEquilibrium eq = FindAttackedEquilibrium(law, &m, v, 0.5, 250.0, 10001);
  ASSERT_TRUE(eq.exists);
  EXPECT_NEAR(eq.spacing, (target - 1.0) / 0.5, 1e-9);
  // g2(0) = 1 (perceived dv = +1 at dv = 0): k1 (s - eta - tau v) + k2 = 0.
  const SensorAttack off = MakeAttack(AttackType::kAdditive, "", "1 + 0*dv");
  const AttackedEquilibrium eq2 = FindAttackedEquilibrium(law, &off, v, 0.5, 250.0, 10001);
  ASSERT_TRUE(eq2.exists);
  EXPECT_NEAR(eq2.spacing, target - p.k2 / p.k1, 1e-9);
  EXPECT_DOUBLE_EQ(eq2.perceived_relative_speed, 1.0);
}

// A falsified beacon acceleration moves a law that reads a_l: at equilibrium the leader cruises
// (a_l = 0), so an additive g4 = 1 feeds a_l = 1 (found by the Ploeg side-by-side: the run
// settled 7.5 m closer than check's equilibrium, which fed a_l = 0 whatever g4 said).
TEST(Equilibrium, ABeaconAccelerationAttackMovesALawThatReadsIt) {
  ExpressionLawParams ep;
  ep.accel = "0.1*(s - 4 - 1.2*v) + 0.5*dv + 0.5*al";
  const ExpressionLaw law(ep);
  const double v = 20.0;  // nominal: s = 4 + 1.2 v = 28 m
  SensorAttack al("al", AttackType::kAdditive, std::nullopt, std::nullopt, {0.0, 100.0}, {"v2"});
  al.SetV2v(std::nullopt, Expression::Compile("1 + 0*al", "al"));
  const AttackedEquilibrium eq = FindAttackedEquilibrium(law, &al, v, 0.5, 250.0, 10001);
  ASSERT_TRUE(eq.exists);
  EXPECT_NEAR(eq.nominal_spacing, 28.0, 1e-9);
  EXPECT_NEAR(eq.spacing, 28.0 - 0.5 / 0.1, 1e-9);  // 0.1 (s - 28) + 0.5 * 1 = 0
  // Multiplicative: a_l g4(a_l) = 0 at a cruising leader, the equilibrium stays.
  SensorAttack mul("m", AttackType::kMultiplicative, std::nullopt, std::nullopt, {0.0, 100.0},
                   {"v2"});
  mul.SetV2v(std::nullopt, Expression::Compile("3 + 0*al", "al"));
  const AttackedEquilibrium eq2 = FindAttackedEquilibrium(law, &mul, v, 0.5, 250.0, 10001);
  ASSERT_TRUE(eq2.exists);
  EXPECT_NEAR(eq2.spacing, 28.0, 1e-9);
}

TEST(Equilibrium, SeveralRootsAreAllReportedAndTheNearestIsChosen) {
  const OvrvLaw law(OvrvParams{});
  // P1(s) = s + 30 sin(s/10) - ... crosses 57.42 several times (non-monotone, outside C).
  const SensorAttack a = MakeAttack(AttackType::kAdditive, "40*sin(s/5)", "");
  const AttackedEquilibrium eq = FindAttackedEquilibrium(law, &a, 21.0, 0.5, 250.0, 10001);
  ASSERT_TRUE(eq.exists);
  EXPECT_GT(eq.roots.size(), 1u);
  // All: the roots of the closed form s + 40 sin(s/5) = 57.42 on [0.5, 250], counted here
  // independently on a grid 100 times finer, each one reported once.
  std::vector<double> expected;
  const auto f = [](double s) { return s + 40.0 * std::sin(s / 5.0) - 57.42; };
  const long n = 1000001;
  for (long i = 0; i + 1 < n; ++i) {
    const double a = 0.5 + 249.5 * static_cast<double>(i) / (n - 1);
    const double b = 0.5 + 249.5 * static_cast<double>(i + 1) / (n - 1);
    if ((f(a) > 0.0) != (f(b) > 0.0)) expected.push_back(0.5 * (a + b));
  }
  ASSERT_EQ(eq.roots.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(eq.roots[i], expected[i], 1e-3) << i;
  for (double r : eq.roots) EXPECT_LE(std::abs(eq.spacing - 57.42), std::abs(r - 57.42) + 1e-12);
}

// The issue-23 laws: LawPartials is each law's closed form in the active mode, and the attacked
// partials of eq. 3.9-3.10 match finite differences of the falsified law inside one mode.
TEST(RdcPartials, Issue23LawsUseTheirClosedFormsAndMatchFiniteDifferencesUnderAttack) {
  const SumoAccLaw acc{SumoAccParams{}};
  const SumoCaccLaw cacc{SumoCaccParams{}};
  const SensorAttack attack = MakeAttack(AttackType::kAdditive, "-0.2*s", "-0.3*dv");
  const SensorAttack attack_dv = MakeAttack(AttackType::kAdditive, "", "-0.3*dv");
  const LinearLaw linear{LinearParams{}};
  ExpressionLawParams ep;
  ep.accel = "0.1*(s - 4 - 1.2*v) + 0.5*dv";
  const ExpressionLaw expression(ep);
  // Gap closing of the ACC (and the CACC's ACC fallback): e = 57.5 - 20 - 5 = 32.5 > 0.
  const Observation obs{60.0, -1.0, 20.0, true};
  const RdcPartials pa = LawPartials(acc, obs);
  EXPECT_DOUBLE_EQ(pa.f_s, 0.04);
  EXPECT_DOUBLE_EQ(pa.f_dv, 0.8);
  EXPECT_DOUBLE_EQ(pa.f_v, -0.04);
  // CACC, cooperative behind a beacon that agrees with the radar (v_l = v + dv): speed control
  // at this 2.9 s time gap; cooperative gap closing at 1.4 s (e = 27.5 - 20 = 7.5 m), where
  // f_s = 0.005/0.1, f_vl = 0.05/0.1 folds into f_dv and f_v = -(0.005 + 0.05)/0.1 + f_vl.
  EXPECT_EQ(LawPartials(cacc, obs).f_dv, 0.0);
  EXPECT_DOUBLE_EQ(LawPartials(cacc, obs).f_v, -0.4);
  const Observation close{30.0, -1.0, 20.0, true};
  EXPECT_NEAR(LawPartials(cacc, close).f_s, 0.05, 1e-12);
  EXPECT_NEAR(LawPartials(cacc, close).f_dv, 0.5, 1e-12);
  EXPECT_NEAR(LawPartials(cacc, close).f_v, -0.05, 1e-12);
  // A falsified beacon g3 = -0.5 vl scales f_vl by 1 + g3' = 0.5 (F_dv = f_vl P3', F_v = f_v +
  // f_vl P3'); a radar attack on dv leaves the cooperative CACC's F_dv alone (it reads v_l).
  SensorAttack v2v("b", AttackType::kAdditive, std::nullopt, std::nullopt, {0.0, 100.0}, {"v2"});
  v2v.SetV2v(Expression::Compile("-0.5*vl", "vl"), std::nullopt);
  const AttackedPartials av = AttackedLawPartials(cacc, &v2v, close);
  EXPECT_NEAR(av.partials.f_dv, 0.25, 1e-9);
  EXPECT_NEAR(av.partials.f_v, -0.55 + 0.25, 1e-9);
  EXPECT_NEAR(AttackedLawPartials(cacc, &attack_dv, close).partials.f_dv, 0.5, 1e-9);
  // Every equilibrium of SUMO's ACC and CACC lies on the e = 0 mode boundary: a root a rounding
  // below it is linearised just above it (ACC gap closing, CACC cooperative gap control), not in
  // collision avoidance. ACC at 21 m/s: s_eq = 2.5 + 21 + 5 = 28.5 m.
  const double below = std::nextafter(28.5, 0.0) - 1e-12;
  EXPECT_DOUBLE_EQ(LawPartials(acc, {below, 0.0, 21.0, true}).f_s, 0.04);
  EXPECT_DOUBLE_EQ(LawPartials(acc, {28.5 - 1e-3, 0.0, 21.0, true}).f_s, 0.8);  // truly below
  EXPECT_NEAR(LawPartials(cacc, {2.5 + 21.0 - 1e-12, 0.0, 21.0, true}).f_s, 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(LawPartials(linear, obs).f_v, -0.02 * 1.71);
  EXPECT_NEAR(LawPartials(expression, obs).f_v, -0.12, 1e-10);
  for (const CarFollowingLaw* law : {static_cast<const CarFollowingLaw*>(&acc),
                                     static_cast<const CarFollowingLaw*>(&linear),
                                     static_cast<const CarFollowingLaw*>(&expression)}) {
    const AttackedPartials ap = AttackedLawPartials(*law, &attack, obs);
    const RdcPartials fd = FiniteDifferences(*law, attack, obs.s, obs.dv, obs.v);
    EXPECT_NEAR(ap.partials.f_s, fd.f_s, 1e-8) << law->Name();
    EXPECT_NEAR(ap.partials.f_dv, fd.f_dv, 1e-8) << law->Name();
    EXPECT_NEAR(ap.partials.f_v, fd.f_v, 1e-8) << law->Name();
  }
  EXPECT_NEAR(AttackedLawPartials(acc, &attack, obs).partials.f_s, 0.04 * 0.8, 1e-12);
}

}  // namespace
}  // namespace accattack
