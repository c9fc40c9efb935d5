#pragma once

#include <limits>
#include <string>
#include <vector>

namespace accattack {

// A piecewise-linear function through knots (x_0, y_0) ... (x_K, y_K), x strictly increasing,
// with exact one-sided slopes. Used for the time profile w(tau) of an attack and for tabulated
// attack functions g1(s), g2(dv) (the functional worst case of seed Remark 3.4).
class PiecewiseLinear {
 public:
  // Beyond the end knots: hold the end value (a weight) or continue the end segment's line
  // (an attack function, so that its slopes stay those of the table everywhere).
  enum class Outside { kHold, kExtend };

  // Throws InvalidInput "<what>: ..." for fewer than 2 knots (1 with kHold), more than
  // kMaxKnots, non-finite values or knots that do not increase strictly.
  PiecewiseLinear(std::vector<double> x, std::vector<double> y, Outside outside,
                  const std::string& what);

  static constexpr size_t kMaxKnots = 10000;

  double operator()(double x) const;
  // The slope on the side `side` of x: +1 the segment right of x, -1 the one left of it. Inside
  // a segment both sides agree; at a knot they are the slopes of its two segments (0 beyond
  // the ends with kHold).
  double Slope(double x, int side) const;
  // Slope of segment i, between knots i and i+1 (i < knots() - 1).
  double SegmentSlope(size_t i) const;

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  size_t knots() const { return x_.size(); }
  Outside outside() const { return outside_; }
  // "x0:y0 x1:y1 ..." with the shortest round-trip numbers.
  std::string Text() const;

 private:
  // Index i of the segment [x_i, x_{i+1}] holding x (0 before the first knot, K-1 after the
  // last), with knots exactly on x_i belonging to the segment on `side`.
  size_t Segment(double x, int side) const;
  std::vector<double> x_;
  std::vector<double> y_;
  Outside outside_;
};

// Where an attack is in its on-interval: the time since it switched on for this vehicle and
// the time until it switches off [s]. Both +inf when unknown (a steady attack).
struct AttackClock {
  double since_onset = std::numeric_limits<double>::infinity();  // tau >= 0
  double until_off = std::numeric_limits<double>::infinity();    // rho >= 0
};

// The time profile w of an attack: perceived = sensed + w * (falsified - sensed), w in [0, 1].
// w(tau, rho) = W_in(tau) * W_out(rho) with
//   W_in: 1 (none), a ramp over rampIn seconds, or a piecewise-linear weight over tau;
//   W_out: 1 (none) or a ramp over the last rampOut seconds before the switch-off.
// A ramp is linear (x) or smooth (3x^2 - 2x^3, C1: the rate is 0 at both ends), x = tau/rampIn.
struct TimeProfile {
  enum class Shape { kLinear, kSmooth };
  double ramp_in_s = 0.0;   // rampIn [s], 0: none; else > 0
  double ramp_out_s = 0.0;  // rampOut [s], 0: none; else > 0
  Shape shape = Shape::kLinear;
  // weight="tau:w ...": tau >= 0 increasing [s], w in [0, 1]; held beyond its knots.
  std::vector<PiecewiseLinear> weight;  // at most one (exclusive with rampIn)

  bool Identity() const { return ramp_in_s == 0.0 && ramp_out_s == 0.0 && weight.empty(); }
  // Throws InvalidInput naming the attribute (rampIn, rampOut, weight) and the expectation.
  void Validate() const;

  double Weight(const AttackClock& c) const;
  // dw/dt [1/s] (tau grows and rho shrinks with t), the right-hand (forward in time) slope at
  // a knot of the weight or the end of a linear ramp.
  double Rate(const AttackClock& c) const;
  // W_in alone and its slope in tau (the onset part).
  double WeightIn(double tau) const;
  double RateIn(double tau) const;
  // The time since onset after which W_in is constant [s] (0 without onset part).
  double Settle() const;
  // Profile times at which W_in changes slope: 0, the ramp's end or the weight's knots.
  std::vector<double> Knots() const;
  // "rampIn=5 smooth, rampOut=5" / "weight 0:0 5:1" / "none".
  std::string Describe() const;
};

const char* ToString(TimeProfile::Shape shape);

}  // namespace accattack
