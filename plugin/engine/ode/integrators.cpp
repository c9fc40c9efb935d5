#include "engine/ode/integrators.h"

#include <algorithm>
#include <cmath>

#include "model/validate.h"
#include "util/error.h"

namespace accattack {

// ---------------------------------------------------------------------------------------------
// RK4

Rk4::Rk4(Eigen::Index dimension)
    : k1_(dimension), k2_(dimension), k3_(dimension), k4_(dimension), tmp_(dimension) {}

void Rk4::Step(const OdeRhs& f, double t, double h, OdeState& y) {
  f(t, y, k1_);
  tmp_ = y + (0.5 * h) * k1_;
  f(t + 0.5 * h, tmp_, k2_);
  tmp_ = y + (0.5 * h) * k2_;
  f(t + 0.5 * h, tmp_, k3_);
  tmp_ = y + h * k3_;
  f(t + h, tmp_, k4_);
  y += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  evaluations_ += 4;
}

// ---------------------------------------------------------------------------------------------
// Dormand-Prince 5(4)

namespace {
// Butcher tableau (Dormand & Prince 1980; Hairer, Norsett & Wanner I, Table II.5.2).
constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                 a54 = -212.0 / 729.0;
constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                 a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
// Fifth-order weights (also the 7th stage: FSAL).
constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                 a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
// Difference between the fifth- and fourth-order weights: the local error estimate.
constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                 e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
// Continuous extension (Hairer's DOPRI5, subroutine CONTD5).
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

constexpr double kFacMin = 0.2;   // smallest step ratio
constexpr double kFacMax = 10.0;  // largest step ratio
}  // namespace

void Dopri5Options::Validate() const {
  RequireInRange("dopri5", "rtol", rtol, 1e-14, 0.1);
  RequirePositive("dopri5", "atol", atol);
  if (!(max_step > 0.0)) RequirePositive("dopri5", "max_step", max_step);
  RequireNonNegative("dopri5", "initial_step", initial_step);
  RequireInRange("dopri5", "safety", safety, 0.0, 1.0, /*upper_open=*/true);
  if (safety <= 0.0) RequirePositive("dopri5", "safety", safety);
  if (max_steps <= 0) RequirePositive("dopri5", "max_steps", static_cast<double>(max_steps));
}

OdeState Dopri5DenseStep::Eval(double t) const {
  const double theta = (t - t0_) / h_;
  const double theta1 = 1.0 - theta;
  return r1_ + theta * (r2_ + theta1 * (r3_ + theta * (r4_ + theta1 * r5_)));
}

Dopri5::Dopri5(const Dopri5Options& options) : opt_(options) { opt_.Validate(); }

double Dopri5::ErrorNorm(const OdeState& y0, const OdeState& y1, const OdeState& err) const {
  const auto scale = opt_.atol + opt_.rtol * y0.cwiseAbs().cwiseMax(y1.cwiseAbs()).array();
  return std::sqrt((err.array() / scale).square().mean());
}

// Hairer, Norsett & Wanner I, Section II.4, "Starting step size".
double Dopri5::InitialStep(const OdeRhs& f, double t0, const OdeState& y0, const OdeState& f0,
                           double span) {
  const auto scale = (opt_.atol + opt_.rtol * y0.cwiseAbs().array()).eval();
  const double d0 = std::sqrt((y0.array() / scale).square().mean());
  const double d1n = std::sqrt((f0.array() / scale).square().mean());
  double h0 = (d0 < 1e-5 || d1n < 1e-5) ? 1e-6 : 0.01 * d0 / d1n;
  h0 = std::min({h0, span, opt_.max_step});
  ytmp_ = y0 + h0 * f0;
  f(t0 + h0, ytmp_, k2_);
  ++stats_.evaluations;
  const double d2 = std::sqrt(((k2_ - f0).array() / scale).square().mean()) / h0;
  const double dmax = std::max(d1n, d2);
  const double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 1.0 / 5.0);
  return std::min({100.0 * h0, h1, opt_.max_step});
}

void Dopri5::Integrate(const OdeRhs& f, double t0, double t_end, OdeState& y,
                       const std::function<void(const Dopri5DenseStep&)>& on_step,
                       const std::function<bool(double t, OdeState& y)>& project) {
  Begin(f, t0, t_end, y);
  while (Step(project)) {
    if (on_step) on_step(dense_);
  }
  y = y_;
}

void Dopri5::Begin(const OdeRhs& f, double t0, double t_end, const OdeState& y) {
  f_ = f;
  t0_ = t0;
  t_end_ = t_end;
  t_ = t0;
  y_ = y;
  steps_ = 0;
  rejected_last_ = false;
  if (!(t_end > t0)) return;
  const Eigen::Index n = y.size();
  for (OdeState* v : {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &ytmp_, &ynew_, &err_}) {
    v->resize(n);
  }
  f_(t_, y_, k1_);  // the RHS may differ from the previous segment's: no FSAL across calls
  ++stats_.evaluations;
  h_try_ = h_ > 0.0 ? h_
                    : (opt_.initial_step > 0.0 ? opt_.initial_step
                                               : InitialStep(f_, t0, y_, k1_, t_end - t0));
  h_try_ = std::min(h_try_, opt_.max_step);
}

// Tries steps from (t_, y_) until one is accepted: the error norm of the step of length hs.
double Dopri5::TryStep(double hs, double t_new) {
  const double t = t_;
  const OdeState& y = y_;
  ytmp_ = y + hs * (a21 * k1_);
  f_(t + c2 * hs, ytmp_, k2_);
  ytmp_ = y + hs * (a31 * k1_ + a32 * k2_);
  f_(t + c3 * hs, ytmp_, k3_);
  ytmp_ = y + hs * (a41 * k1_ + a42 * k2_ + a43 * k3_);
  f_(t + c4 * hs, ytmp_, k4_);
  ytmp_ = y + hs * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
  f_(t + c5 * hs, ytmp_, k5_);
  ytmp_ = y + hs * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
  f_(t_new, ytmp_, k6_);
  ynew_ = y + hs * (a71 * k1_ + a73 * k3_ + a74 * k4_ + a75 * k5_ + a76 * k6_);
  f_(t_new, ynew_, k7_);
  stats_.evaluations += 6;
  err_ = hs * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
  const double err = ErrorNorm(y, ynew_, err_);
  if (!std::isfinite(err)) {
    throw SimulationError("dopri5: non-finite state or error estimate at t = " + FormatNumber(t) +
                          " s (h = " + FormatNumber(hs) + " s)");
  }
  return err;
}

void Dopri5::KeepDense(double hs, double t_new) {
  dense_.t0_ = t_;
  dense_.t1_ = t_new;
  dense_.h_ = hs;
  dense_.r1_ = y_;
  dense_.r2_ = ynew_ - y_;
  dense_.r3_ = hs * k1_ - dense_.r2_;
  dense_.r4_ = dense_.r2_ - hs * k7_ - dense_.r3_;
  dense_.r5_ = hs * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
  dense_.y1_ = ynew_;
}

bool Dopri5::Step(const std::function<bool(double t, OdeState& y)>& project) {
  while (t_ < t_end_) {
    if (++steps_ > opt_.max_steps) {
      throw SimulationError("dopri5: more than " + std::to_string(opt_.max_steps) +
                            " steps between t = " + FormatNumber(t0_) + " s and " +
                            FormatNumber(t_end_) + " s");
    }
    // Land exactly on t_end; never leave a sliver shorter than 1 % of a step before it.
    const bool last = t_ + 1.01 * h_try_ >= t_end_;
    const double hs = last ? t_end_ - t_ : h_try_;  // the step taken now
    if (hs <= 1e-12 * std::max(1.0, std::abs(t_))) {
      throw SimulationError("dopri5: step size underflow (h = " + FormatNumber(hs) +
                            " s) at t = " + FormatNumber(t_) + " s");
    }
    const double t_new = last ? t_end_ : t_ + hs;
    const double err = TryStep(hs, t_new);
    const double fac =
        err == 0.0 ? kFacMax : std::clamp(opt_.safety * std::pow(err, -0.2), kFacMin, kFacMax);
    if (err > 1.0) {
      ++stats_.rejected;
      h_try_ = hs * std::min(1.0, fac);
      rejected_last_ = true;
      continue;
    }
    ++stats_.accepted;
    KeepDense(hs, t_new);
    y_ = ynew_;
    t_ = t_new;
    k1_ = k7_;  // FSAL
    if (project && project(t_, y_)) {
      f_(t_, y_, k1_);
      ++stats_.evaluations;
    }
    const double h_next = std::min(hs * (rejected_last_ ? std::min(1.0, fac) : fac), opt_.max_step);
    rejected_last_ = false;
    if (last) {
      h_ = std::min(std::max(h_try_, h_next), opt_.max_step);  // the untruncated proposal
    } else {
      h_try_ = h_next;
    }
    return true;
  }
  return false;
}

}  // namespace accattack
