// Ridders' extrapolated differences: accurate, with an error estimate that bounds the error,
// and never evaluating outside the interval it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/derivative.h"
#include "util/error.h"

namespace accattack {
namespace {

TEST(Derivative, SmoothFunctionsToNearMachinePrecisionWithAnHonestErrorEstimate) {
  const struct {
    ScalarFunction f, df;
    double x;
  } cases[] = {
      {[](double x) { return std::sin(x); }, [](double x) { return std::cos(x); }, 1.3},
      {[](double x) { return std::sin(x); }, [](double x) { return std::cos(x); }, 249.0},
      {[](double x) { return std::exp(0.05 * x); }, [](double x) { return 0.05 * std::exp(0.05 * x); }, 200.0},
      {[](double x) { return 1.0 / x; }, [](double x) { return -1.0 / (x * x); }, 0.7},
      {[](double x) { return 0.4 * std::sin(x) - 0.5 * x; },
       [](double x) { return 0.4 * std::cos(x) - 0.5; }, -17.0},
      {[](double x) { return std::sin(40.0 * x); }, [](double x) { return 40.0 * std::cos(40.0 * x); }, 3.0},
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& c : cases) {
    const DerivativeEstimate d = Differentiate(c.f, c.x, -inf, inf);
    const double truth = c.df(c.x);
    EXPECT_TRUE(d.trusted) << "x = " << c.x << " error " << d.error;
    EXPECT_EQ(d.side, 0);
    EXPECT_NEAR(d.value, truth, 1e-8 * std::max(1.0, std::abs(truth))) << "x = " << c.x;
    // The estimate is an upper bound of the actual error, up to round-off.
    EXPECT_LE(std::abs(d.value - truth), 10.0 * d.error + 1e-13 * std::max(1.0, std::abs(truth)))
        << "x = " << c.x;
  }
}

TEST(Derivative, UsesOneSidedDifferencesAtTheEndsAndNeverLeavesTheInterval) {
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  // sqrt(x - 0.4) is NaN below 0.4: evaluating outside [0.5, 2] would poison the estimate.
  const ScalarFunction f = [&](double x) {
    lowest = std::min(lowest, x);
    highest = std::max(highest, x);
    return std::sqrt(x - 0.4) + x * x;
  };
  const auto df = [](double x) { return 0.5 / std::sqrt(x - 0.4) + 2.0 * x; };
  for (double x : {0.5, 0.5 + 1e-3, 1.0, 2.0 - 1e-4, 2.0}) {
    lowest = std::numeric_limits<double>::infinity();
    highest = -lowest;
    const DerivativeEstimate d = Differentiate(f, x, 0.5, 2.0);
    EXPECT_GE(lowest, 0.5) << x;
    EXPECT_LE(highest, 2.0) << x;
    EXPECT_TRUE(d.trusted) << x << " error " << d.error;
    EXPECT_NEAR(d.value, df(x), 1e-6) << x;
  }
  EXPECT_EQ(Differentiate(f, 0.5, 0.5, 2.0).side, +1);
  EXPECT_EQ(Differentiate(f, 2.0, 0.5, 2.0).side, -1);
}

TEST(Derivative, NonFiniteOrNonDifferentiableIsUntrusted) {
  const double inf = std::numeric_limits<double>::infinity();
  const DerivativeEstimate pole = Differentiate([](double x) { return 1.0 / x; }, 0.0, -inf, inf);
  EXPECT_FALSE(pole.trusted);
  const DerivativeEstimate nan =
      Differentiate([](double x) { return std::log(x); }, -1.0, -inf, inf);
  EXPECT_FALSE(nan.trusted);
  EXPECT_FALSE(Differentiate([](double) { return std::nan(""); }, 1.0, -inf, inf).trusted);
  // A jump at x: the quotients grow like 1/(2h) and the tableau disagrees with itself.
  const DerivativeEstimate jump =
      Differentiate([](double x) { return x < 0.0 ? 0.0 : 1.0; }, 0.0, -inf, inf);
  EXPECT_FALSE(jump.trusted) << jump.value << " " << jump.error;
  // Outside the interval: no estimate.
  EXPECT_FALSE(Differentiate([](double x) { return x; }, 3.0, 0.0, 1.0).trusted);
}

TEST(Derivative, OptionsAreValidated) {
  DerivativeOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.step_ratio = 1.0;
  EXPECT_THROW(o.Validate(), InvalidInput);
  o = {};
  o.max_rows = 1;
  EXPECT_THROW(o.Validate(), InvalidInput);
  o = {};
  o.initial_step = 0.0;
  EXPECT_THROW(o.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
