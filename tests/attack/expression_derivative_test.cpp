// Exact derivatives of the attack functions (issue 33, docs/synthesis.md "Exact derivatives"):
// the symbolic partials (GiNaC, handed back to muParser) against Ridders' numeric ones on a set
// of expressions, the rule for what has none (tables, code, piecewise and unknown functions),
// and the runtime paths that use them (AttackPartial, the perceived slopes, the cross terms).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/derivative.h"
#include "analysis/linearization.h"
#include "attack/expression.h"
#include "attack/expression_derivative.h"
#include "attack/sensor_attack.h"
#include "model/laws/ovrv_law.h"

namespace accattack {
namespace {

const std::vector<std::string> kAll = {"s", "dv", "v", "tau"};

// Ridders' derivative of g in `variable` at p (the reference).
double Numeric(const Expression& g, const std::string& variable, const AttackPoint& p) {
  const ScalarFunction f = [&](double x) { return g.At(WithValue(p, variable, x)); };
  const double lo = variable == "dv" ? -1e9 : 0.0;
  const DerivativeEstimate d = Differentiate(f, PointValue(p, variable), lo, 1e9);
  EXPECT_TRUE(d.trusted) << g.text() << " d/d" << variable;
  return d.value;
}

struct Case {
  const char* text;
  const char* own;
};

TEST(ExpressionDerivative, SymbolicPartialsEqualNumericOnes) {
  const std::map<std::string, double> constants = {{"r1", -0.37}, {"c", 2.5}};
  const std::vector<Case> cases = {
      {"r1*s", "s"},
      {"-0.9*s", "s"},
      {"0.4*sin(s) - 0.5*s", "s"},
      {"-s^2/100 + 3.5e-2*s*tau", "s"},
      {"r1*s*(1 - exp(-tau/c))", "s"},
      {"sqrt(s)*cos(tau) + tanh(dv)", "s"},
      {"abs(dv - 1)*0.3 + atan(s/10)", "dv"},
      {"ln(1 + s) - 1/(1 + tau^2)", "s"},
      {"c*s/(v + 1) + asinh(dv)*sinh(0.1*tau)", "s"},
      {"_pi*s + _e^(0.01*s)", "s"},
      {"(s+1)^1.5 - cosh(0.01*s)", "s"},
  };
  const std::vector<AttackPoint> points = {{12.0, -1.5, 20.0, 3.0}, {57.4, 0.7, 9.0, 31.5},
                                           {0.8, 2.2, 1.0, 0.25}};
  for (const Case& c : cases) {
    const Expression g = Expression::Compile(c.text, c.own, constants, kAll);
    for (const std::string var : kAll) {
      if (!g.Uses(var)) continue;
      const Expression* d = g.Partial(var);
      ASSERT_NE(d, nullptr) << c.text << " d/d" << var;
      for (const AttackPoint& p : points) {
        const double exact = d->At(p);
        EXPECT_NEAR(exact, Numeric(g, var, p), 1e-7 * std::max(1.0, std::abs(exact)))
            << c.text << " d/d" << var << " at s=" << p.s << ", " << d->text();
        // The exact partial agrees with AttackPartial (which now returns it).
        EXPECT_EQ(AttackPartial(g, var, p), exact);
      }
    }
  }
}

TEST(ExpressionDerivative, SecondPartialsOfTheDerivative) {
  const Expression g = Expression::Compile("0.4*sin(s)*tau - 0.01*s^3", "s", {}, kAll);
  const Expression* gs = g.Partial("s");
  ASSERT_NE(gs, nullptr);
  const Expression* gss = gs->Partial("s");
  const Expression* gst = gs->Partial("tau");
  ASSERT_NE(gss, nullptr);
  ASSERT_NE(gst, nullptr);
  const AttackPoint p{3.0, 0.0, 0.0, 2.0};
  EXPECT_NEAR(gss->At(p), -0.4 * std::sin(3.0) * 2.0 - 0.06 * 3.0, 1e-13);
  EXPECT_NEAR(gst->At(p), 0.4 * std::cos(3.0), 1e-13);
}

TEST(ExpressionDerivative, DecimalLiteralsKeepMuParsersValues) {
  // 0.1 is not exact in binary; the derivative must use the same double as the function.
  const Expression g = Expression::Compile("0.1*s + 1e-3*s^2", "s");
  const Expression* d = g.Partial("s");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ((*d)(2.0), 0.1 + 2.0 * 1e-3 * 2.0);
  EXPECT_EQ((*d)(0.0), 0.1);
}

TEST(ExpressionDerivative, WhatHasNoSymbolicFormFallsBackToNumeric) {
  // Piecewise (comparisons, ?:), functions GiNaC does not share with muParser, signed powers.
  for (const char* text : {"-0.5*s*(tau>5)", "s<10 ? -s : -10", "min(s, 20) - 20", "max(-s, -30)",
                           "log(s)", "log10(s)", "sign(s)*s", "rint(s)", "s^-1", "2^s^2"}) {
    std::string why;
    EXPECT_FALSE(DifferentiateText(text, "s", kAll, {}, &why)) << text;
    EXPECT_FALSE(why.empty()) << text;
    const Expression g = Expression::Compile(text, "s", {}, kAll);
    EXPECT_EQ(g.Partial("s"), nullptr) << text;
    // AttackPartial keeps its numeric derivative there.
    const AttackPoint p{12.0, 0.0, 0.0, 7.0};
    const double numeric = AttackPartial(g, "s", p);
    EXPECT_TRUE(std::isfinite(numeric)) << text;
  }
  const Expression g = Expression::Compile("min(s, 20) - 20", "s");
  EXPECT_NEAR(AttackPartial(g, "s", {12.0, 0.0, 0.0, 0.0}), 1.0, 1e-9);
}

TEST(ExpressionDerivative, TablesAndCodeHaveNoSymbolicPartial) {
  const Expression t =
      Expression::Table(PiecewiseLinear({0.0, 10.0, 20.0}, {0.0, -5.0, -5.0}, PiecewiseLinear::Outside::kExtend, "t"),
                        "0:0 10:-5 20:-5", "s");
  EXPECT_EQ(t.Partial("s"), nullptr);
  EXPECT_FALSE(t.ExactDerivative(5.0));
  // The table's slopes are exact already (AttackPartial, both sides at a knot).
  EXPECT_EQ(AttackPartial(t, "s", {10.0, 0, 0, 0}, +1), 0.0);
  EXPECT_EQ(AttackPartial(t, "s", {10.0, 0, 0, 0}, -1), -0.5);
  const Expression code = Expression::FromFunction([](double s) { return -0.5 * s; }, "python", "s");
  EXPECT_EQ(code.Partial("s"), nullptr);
  EXPECT_FALSE(code.ExactDerivative(1.0));
  const Expression given = Expression::FromFunction([](double s) { return -0.5 * s; }, "python", "s",
                                                    [](double) { return -0.5; });
  EXPECT_EQ(*given.ExactDerivative(3.0), -0.5);
}

TEST(ExpressionDerivative, NonFiniteExactPartialUsesTheNumericOne) {
  // d|dv|/ddv = dv/|dv| is 0/0 at dv = 0: AttackPartial takes the central difference there (0).
  const Expression g = Expression::Compile("abs(dv)", "dv");
  const Expression* d = g.Partial("dv");
  ASSERT_NE(d, nullptr);
  EXPECT_FALSE(std::isfinite((*d)(0.0)));
  EXPECT_EQ(AttackPartial(g, "dv", {0, 0.0, 0, 0}), 0.0);
  EXPECT_EQ(AttackPartial(g, "dv", {0, -2.0, 0, 0}), -1.0);
}

// The perceived slope is exact inside the measurement's domain and, outside it (a spacing
// below 0 after a collision, as in Case 6's run), untrusted as the numeric one was on main.
TEST(ExpressionDerivative, OutsideTheDomainTheSlopeStaysUntrusted) {
  const Expression g = Expression::Compile("sin(s) + 20*s", "s");
  const double inf = std::numeric_limits<double>::infinity();
  const PerceivedSlope in = PerceivedMeasurementSlope(&g, AttackType::kAdditive, 5.0, 0.0, inf);
  EXPECT_TRUE(in.trusted);
  EXPECT_EQ(in.error, 0.0);
  EXPECT_DOUBLE_EQ(in.derivative, std::cos(5.0) + 20.0);
  const PerceivedSlope out = PerceivedMeasurementSlope(&g, AttackType::kAdditive, -5.0, 0.0, inf);
  EXPECT_FALSE(out.trusted);
}

// The consistent pair's cross term dP2/ds = w' A_s + w (A_ss dv + A_taus) in closed form equals
// Ridders' differences of SensorAttack::Apply (what AttackedLawPartials computed before).
TEST(ExpressionDerivative, ConsistentPairCrossTermsEqualDifferencesOfApply) {
  const OvrvLaw law(OvrvParams{});
  for (const char* text : {"-0.9*s", "-0.3*s - 0.002*s^2*sin(0.1*tau)"}) {
    SensorAttack a("a", AttackType::kAdditive, Expression::Compile(text, "s", {}, {"tau"}), std::nullopt,
                   {0.0, 1e9}, {"v2"});
    TimeProfile p;
    p.ramp_in_s = 20.0;
    p.shape = TimeProfile::Shape::kSmooth;
    a.SetProfile(p);
    a.SetConsistent(true);
    const AttackClock clock{7.5, 1e9};
    const Observation truth{40.0, -1.2, 20.0, true};
    const AttackedPartials exact = AttackedLawPartials(law, &a, truth, {}, {}, clock);
    const ScalarFunction p2 = [&](double s) {
      Observation o = truth;
      o.s = s;
      return a.Apply(o, clock).dv;
    };
    const DerivativeEstimate ref = Differentiate(p2, truth.s, 0.0, 1e9);
    ASSERT_TRUE(ref.trusted);
    EXPECT_NEAR(exact.p2_s, ref.value, 1e-9) << text;
    EXPECT_EQ(exact.p1_dv, 0.0);
    EXPECT_EQ(exact.p2_v, 0.0);
    EXPECT_TRUE(exact.trusted);
  }
}

}  // namespace
}  // namespace accattack
