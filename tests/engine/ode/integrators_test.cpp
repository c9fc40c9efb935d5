// Contracts of the ODE engine's integrators on problems with closed-form solutions.
#include "engine/ode/integrators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "util/error.h"

namespace accattack {
namespace {

// y' = y, y(0) = 1: y = e^t.
void Growth(double /*t*/, const OdeState& y, OdeState& dy) { dy = y; }

// Harmonic oscillator x'' = -x: (x, v) = (cos t, -sin t).
void Oscillator(double /*t*/, const OdeState& y, OdeState& dy) {
  dy[0] = y[1];
  dy[1] = -y[0];
}

double Rk4Error(double h) {
  Rk4 rk4(1);
  OdeState y = OdeState::Constant(1, 1.0);
  const int n = static_cast<int>(std::lround(1.0 / h));
  for (int k = 0; k < n; ++k) rk4.Step(Growth, k * h, h, y);
  return std::abs(y[0] - std::exp(1.0));
}

TEST(Rk4, IsFourthOrder) {
  const double e1 = Rk4Error(0.1);
  const double e2 = Rk4Error(0.05);
  // Global error C h^4: halving h divides it by 16.
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1);
  EXPECT_LT(e2, 1e-6);
}

TEST(Rk4, CountsFourEvaluationsPerStep) {
  Rk4 rk4(1);
  OdeState y = OdeState::Constant(1, 1.0);
  for (int k = 0; k < 7; ++k) rk4.Step(Growth, 0.1 * k, 0.1, y);
  EXPECT_EQ(rk4.evaluations(), 28);
}

TEST(Dopri5, MeetsItsToleranceOnTheOscillator) {
  for (const double rtol : {1e-4, 1e-7, 1e-10}) {
    Dopri5Options opt;
    opt.rtol = rtol;
    opt.atol = rtol;
    Dopri5 dopri(opt);
    OdeState y(2);
    y << 1.0, 0.0;
    const double t_end = 10.0;
    dopri.Integrate(Oscillator, 0.0, t_end, y, {});
    const double err = std::hypot(y[0] - std::cos(t_end), y[1] + std::sin(t_end));
    // Local error per step <= tolerance; over ~1.6 periods the global error stays within a
    // small multiple of it.
    EXPECT_LT(err, 50.0 * rtol) << "rtol " << rtol;
    EXPECT_GT(dopri.stats().accepted, 0);
  }
}

TEST(Dopri5, TighterToleranceTakesMoreSteps) {
  long previous = 0;
  for (const double rtol : {1e-3, 1e-6, 1e-9}) {
    Dopri5Options opt;
    opt.rtol = rtol;
    opt.atol = rtol;
    Dopri5 dopri(opt);
    OdeState y(2);
    y << 1.0, 0.0;
    dopri.Integrate(Oscillator, 0.0, 10.0, y, {});
    EXPECT_GT(dopri.stats().accepted, previous) << "rtol " << rtol;
    previous = dopri.stats().accepted;
  }
}

TEST(Dopri5, EndsExactlyOnTheSegmentEndAndHonoursMaxStep) {
  Dopri5Options opt;
  opt.max_step = 0.3;
  Dopri5 dopri(opt);
  OdeState y = OdeState::Constant(1, 1.0);
  std::vector<double> ends;
  dopri.Integrate(Growth, 0.0, 2.05, y, [&](const Dopri5DenseStep& s) {
    EXPECT_LE(s.h(), 0.3 + 1e-15);
    ends.push_back(s.t1());
  });
  ASSERT_FALSE(ends.empty());
  EXPECT_EQ(ends.back(), 2.05);  // bit-exact: no overshoot into the next segment
  EXPECT_NEAR(y[0], std::exp(2.05), 1e-5);
}

TEST(Dopri5, DenseOutputInterpolatesItsEndpointsExactly) {
  Dopri5 dopri(Dopri5Options{});
  OdeState y(2);
  y << 1.0, 0.0;
  OdeState y0 = y;
  dopri.Integrate(Oscillator, 0.0, 3.0, y, [&](const Dopri5DenseStep& s) {
    EXPECT_LT((s.Eval(s.t0()) - y0).norm(), 1e-15);
    EXPECT_LT((s.Eval(s.t1()) - s.y1()).norm(), 1e-14);
    y0 = s.y1();
  });
}

// One step of length h from the exact state; error of the interpolant at the middle.
double MidpointDenseError(double h) {
  Dopri5Options opt;
  opt.initial_step = h;
  opt.max_step = h;
  opt.rtol = 0.1;  // accept the step whatever its error
  opt.atol = 0.1;
  Dopri5 dopri(opt);
  OdeState y(2);
  y << 1.0, 0.0;
  double err = 0.0;
  dopri.Integrate(Oscillator, 0.0, h, y, [&](const Dopri5DenseStep& s) {
    const OdeState mid = s.Eval(0.5 * h);
    err = std::hypot(mid[0] - std::cos(0.5 * h), mid[1] + std::sin(0.5 * h));
  });
  return err;
}

TEST(Dopri5, DenseOutputHasLocalErrorOfOrderFive) {
  // The continuous extension is of order 4: local error C h^5, so halving h divides it by 32.
  // (A wrong coefficient in the d_i set drops this to h^2 or h^3.)
  const double e1 = MidpointDenseError(0.4);
  const double e2 = MidpointDenseError(0.2);
  EXPECT_GT(std::log2(e1 / e2), 4.5);
  EXPECT_LT(e2, 1e-6);
}

TEST(Dopri5, StopsAtABreakpointSoADiscontinuityCostsNothing) {
  // y' = +1 before t = 1 and -1 after: integrating [0, 1] and [1, 2] as two segments gives
  // y(2) = 0 to rounding; one segment across the jump would need many rejected steps.
  Dopri5 dopri(Dopri5Options{});
  OdeState y = OdeState::Zero(1);
  dopri.Integrate([](double, const OdeState&, OdeState& dy) { dy[0] = 1.0; }, 0.0, 1.0, y, {});
  EXPECT_NEAR(y[0], 1.0, 1e-14);
  dopri.Integrate([](double, const OdeState&, OdeState& dy) { dy[0] = -1.0; }, 1.0, 2.0, y, {});
  EXPECT_NEAR(y[0], 0.0, 1e-14);
  EXPECT_EQ(dopri.stats().rejected, 0);
}

TEST(Dopri5, ProjectionHookCorrectsTheStateAfterEachStep) {
  // y' = -1 from y = 0.5, clamped at 0: the projection keeps y >= 0 and y ends at exactly 0.
  Dopri5Options opt;
  opt.max_step = 0.1;
  Dopri5 dopri(opt);
  OdeState y = OdeState::Constant(1, 0.5);
  int projected = 0;
  dopri.Integrate([](double, const OdeState&, OdeState& dy) { dy[0] = -1.0; }, 0.0, 2.0, y,
                  [&](const Dopri5DenseStep& s) { EXPECT_GE(s.y1()[0], -0.1 - 1e-12); },
                  [&](double, OdeState& yy) {
                    if (yy[0] >= 0.0) return false;
                    yy[0] = 0.0;
                    ++projected;
                    return true;
                  });
  EXPECT_EQ(y[0], 0.0);
  EXPECT_GT(projected, 0);
}

TEST(Dopri5, RejectsBadOptions) {
  Dopri5Options opt;
  opt.rtol = 0.0;
  EXPECT_THROW(Dopri5{opt}, InvalidInput);
  opt = Dopri5Options{};
  opt.atol = -1.0;
  EXPECT_THROW(Dopri5{opt}, InvalidInput);
  opt = Dopri5Options{};
  opt.max_step = 0.0;
  EXPECT_THROW(Dopri5{opt}, InvalidInput);
  opt = Dopri5Options{};
  opt.safety = 1.5;
  EXPECT_THROW(Dopri5{opt}, InvalidInput);
}

TEST(Dopri5, NonFiniteRhsIsASimulationError) {
  Dopri5 dopri(Dopri5Options{});
  OdeState y = OdeState::Constant(1, 1.0);
  EXPECT_THROW(
      dopri.Integrate([](double, const OdeState&, OdeState& dy) { dy[0] = NAN; }, 0.0, 1.0, y, {}),
      SimulationError);
}

}  // namespace
}  // namespace accattack
