#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>

namespace accattack {

// State of an ODE system and its right-hand side dy/dt = f(t, y). `dydt` arrives sized like y.
using OdeState = Eigen::VectorXd;
using OdeRhs = std::function<void(double t, const OdeState& y, OdeState& dydt)>;

// Classical fourth-order Runge-Kutta with a fixed step (Hairer, Norsett & Wanner, "Solving
// Ordinary Differential Equations I", Table II.1.2). Holds its work vectors.
class Rk4 {
 public:
  explicit Rk4(Eigen::Index dimension);
  // Advances y from t to t + h. The RHS must be smooth on [t, t + h].
  void Step(const OdeRhs& f, double t, double h, OdeState& y);
  long evaluations() const { return evaluations_; }

 private:
  OdeState k1_, k2_, k3_, k4_, tmp_;
  long evaluations_ = 0;
};

// Options of the Dormand-Prince 5(4) integrator (Hairer's DOPRI5; Matlab's ode45).
struct Dopri5Options {
  double rtol = 1e-6;  // relative tolerance [-], in [1e-14, 0.1]
  double atol = 1e-6;  // absolute tolerance [units of y], > 0
  double max_step = std::numeric_limits<double>::infinity();  // largest step, > 0
  double initial_step = 0.0;    // first step; 0 = Hairer's automatic estimate; >= 0
  double safety = 0.9;          // step-size safety factor [-], in (0, 1)
  long max_steps = 10'000'000;  // accepted + rejected steps per Integrate call, > 0

  void Validate() const;
};

// One accepted step [t0, t0 + h] with the continuous extension of order 4 (Hairer, Norsett &
// Wanner I, Section II.6, "dense output" of DOPRI5).
class Dopri5DenseStep {
 public:
  double t0() const { return t0_; }
  double t1() const { return t1_; }
  double h() const { return h_; }
  const OdeState& y1() const { return y1_; }
  // The interpolant at t in [t0, t1]: y0 at t0, y1 at t1, local error O(h^5) in between.
  OdeState Eval(double t) const;

 private:
  friend class Dopri5;
  double t0_ = 0.0;
  double t1_ = 0.0;
  double h_ = 0.0;
  OdeState r1_, r2_, r3_, r4_, r5_, y1_;
};

struct Dopri5Stats {
  long accepted = 0;
  long rejected = 0;
  long evaluations = 0;
};

// Dormand & Prince (1980) embedded 5(4) pair, FSAL, local extrapolation, error per component
// scaled by atol + rtol * max(|y0|, |y1|) in the RMS norm, step ratio in [0.2, 10] with safety
// factor and no growth right after a rejection (Hairer's DOPRI5 controller without the PI term).
class Dopri5 {
 public:
  explicit Dopri5(const Dopri5Options& options);

  // Integrates from (t0, y) to exactly t_end, where the RHS must be smooth: discontinuities
  // (attack windows) belong at segment ends, so call once per segment. `on_step` sees every
  // accepted step (for dense output). `project`, if set, may correct the end state of a step
  // (e.g. keep speeds in bounds) and returns true when it changed it. The last step size is
  // remembered as the first guess of the next call. Throws SimulationError on step underflow,
  // too many steps or a non-finite error estimate.
  void Integrate(const OdeRhs& f, double t0, double t_end, OdeState& y,
                 const std::function<void(const Dopri5DenseStep&)>& on_step,
                 const std::function<bool(double t, OdeState& y)>& project = {});

  // The same one accepted step at a time, for a caller that owns the loop: Begin a segment,
  // then Step() until it returns false (the segment's end is reached). After a true, dense()
  // is the accepted step and y(), t() its end. Integrate is Begin + Step.
  void Begin(const OdeRhs& f, double t0, double t_end, const OdeState& y);
  bool Step(const std::function<bool(double t, OdeState& y)>& project = {});
  const Dopri5DenseStep& dense() const { return dense_; }
  const OdeState& y() const { return y_; }
  double t() const { return t_; }

  const Dopri5Stats& stats() const { return stats_; }

 private:
  double InitialStep(const OdeRhs& f, double t0, const OdeState& y0, const OdeState& f0,
                     double span);
  double ErrorNorm(const OdeState& y0, const OdeState& y1, const OdeState& err) const;
  double TryStep(double hs, double t_new);
  void KeepDense(double hs, double t_new);

  Dopri5Options opt_;
  double h_ = 0.0;  // step to try first in the next segment (0: unknown)
  Dopri5Stats stats_;
  // The segment being integrated (Begin).
  OdeRhs f_;
  double t0_ = 0.0, t_end_ = 0.0, t_ = 0.0, h_try_ = 0.0;
  OdeState y_;
  long steps_ = 0;
  bool rejected_last_ = false;
  OdeState k1_, k2_, k3_, k4_, k5_, k6_, k7_, ytmp_, ynew_, err_;
  Dopri5DenseStep dense_;
};

}  // namespace accattack
