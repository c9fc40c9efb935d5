#include "attack/profile.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace accattack {

PiecewiseLinear::PiecewiseLinear(std::vector<double> x, std::vector<double> y, Outside outside,
                                 const std::string& what)
    : x_(std::move(x)), y_(std::move(y)), outside_(outside) {
  const size_t min_knots = outside == Outside::kHold ? 1 : 2;
  if (x_.size() != y_.size()) throw InvalidInput(what + ": as many knots as values are needed");
  if (x_.size() < min_knots) {
    throw InvalidInput(what + ": " + std::to_string(x_.size()) + " knot(s), expected at least " +
                       std::to_string(min_knots));
  }
  if (x_.size() > kMaxKnots) {
    throw InvalidInput(what + ": " + std::to_string(x_.size()) + " knots, expected at most " +
                       std::to_string(kMaxKnots));
  }
  for (size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      throw InvalidInput(what + ": knot " + std::to_string(i + 1) + " (" + FormatNumber(x_[i]) +
                         ":" + FormatNumber(y_[i]) + ") is not finite");
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      throw InvalidInput(what + ": knot " + std::to_string(i + 1) + " at " + FormatNumber(x_[i]) +
                         " does not come after " + FormatNumber(x_[i - 1]) +
                         " (knots must increase strictly)");
    }
  }
}

size_t PiecewiseLinear::Segment(double x, int side) const {
  const size_t n = x_.size();
  if (n < 2) return 0;
  // First knot > x (side +1) or >= x (side -1): x on a knot belongs to the segment on `side`.
  const auto it = side >= 0 ? std::upper_bound(x_.begin(), x_.end(), x)
                            : std::lower_bound(x_.begin(), x_.end(), x);
  const size_t k = static_cast<size_t>(it - x_.begin());
  if (k == 0) return 0;
  return std::min(k - 1, n - 2);
}

double PiecewiseLinear::SegmentSlope(size_t i) const {
  return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
}

double PiecewiseLinear::operator()(double x) const {
  const size_t n = x_.size();
  if (n == 1) return y_[0];
  if (outside_ == Outside::kHold) {
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
  }
  const size_t i = Segment(x, +1);
  // Exact at the knots; linear in between (and on the extended end segments).
  if (x == x_[i]) return y_[i];
  if (x == x_[i + 1]) return y_[i + 1];
  return y_[i] + SegmentSlope(i) * (x - x_[i]);
}

double PiecewiseLinear::Slope(double x, int side) const {
  const size_t n = x_.size();
  if (n == 1) return 0.0;
  if (outside_ == Outside::kHold) {
    if (x < x_.front() || (x == x_.front() && side < 0)) return 0.0;
    if (x > x_.back() || (x == x_.back() && side > 0)) return 0.0;
  }
  return SegmentSlope(Segment(x, side));
}

std::string PiecewiseLinear::Text() const {
  std::string out;
  for (size_t i = 0; i < x_.size(); ++i) {
    out += (i ? " " : "") + FormatNumber(x_[i]) + ":" + FormatNumber(y_[i]);
  }
  return out;
}

const char* ToString(TimeProfile::Shape shape) {
  return shape == TimeProfile::Shape::kLinear ? "linear" : "smooth";
}

namespace {

double RampValue(double x, TimeProfile::Shape shape) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return shape == TimeProfile::Shape::kLinear ? x : x * x * (3.0 - 2.0 * x);
}

// d(ramp)/dx, the right-hand slope (x grows).
double RampSlope(double x, TimeProfile::Shape shape) {
  if (x < 0.0 || x >= 1.0) return 0.0;
  return shape == TimeProfile::Shape::kLinear ? 1.0 : 6.0 * x * (1.0 - x);
}

// The slope of the ramp when x shrinks (the ramp-out: rho falls with time): the left-hand one.
double RampSlopeFalling(double x, TimeProfile::Shape shape) {
  if (x <= 0.0 || x > 1.0) return 0.0;
  return shape == TimeProfile::Shape::kLinear ? 1.0 : 6.0 * x * (1.0 - x);
}

}  // namespace

void TimeProfile::Validate() const {
  const auto ramp = [](const char* name, double x) {
    if (!(x == 0.0 || (x > 0.0 && x <= 1e9))) {
      throw InvalidInput(std::string(name) + "=" + FormatNumber(x) +
                         ", expected a duration > 0 and <= 1e+09 [s]");
    }
  };
  ramp("rampIn", ramp_in_s);
  ramp("rampOut", ramp_out_s);
  if (!weight.empty()) {
    if (ramp_in_s > 0.0) throw InvalidInput("weight and rampIn both shape the onset: use one");
    const PiecewiseLinear& w = weight.front();
    for (size_t i = 0; i < w.knots(); ++i) {
      if (!(w.x()[i] >= 0.0 && w.x()[i] <= 1e9)) {
        throw InvalidInput("weight: knot " + std::to_string(i + 1) + " at tau = " +
                           FormatNumber(w.x()[i]) + ", expected a time since onset >= 0 and <= 1e+09 [s]");
      }
      if (!(w.y()[i] >= 0.0 && w.y()[i] <= 1.0)) {
        throw InvalidInput("weight: knot " + std::to_string(i + 1) + " has w = " +
                           FormatNumber(w.y()[i]) + ", expected a weight in [0, 1]");
      }
    }
  }
}

double TimeProfile::WeightIn(double tau) const {
  if (!weight.empty()) return weight.front()(tau);
  if (ramp_in_s > 0.0) return RampValue(tau / ramp_in_s, shape);
  return 1.0;
}

double TimeProfile::RateIn(double tau) const {
  if (!weight.empty()) return weight.front().Slope(tau, +1);
  if (ramp_in_s > 0.0) return RampSlope(tau / ramp_in_s, shape) / ramp_in_s;
  return 0.0;
}

double TimeProfile::Weight(const AttackClock& c) const {
  const double in = WeightIn(c.since_onset);
  if (ramp_out_s <= 0.0) return in;
  return in * RampValue(c.until_off / ramp_out_s, shape);
}

double TimeProfile::Rate(const AttackClock& c) const {
  const double in = WeightIn(c.since_onset);
  const double rate_in = RateIn(c.since_onset);
  if (ramp_out_s <= 0.0) return rate_in;
  const double x = c.until_off / ramp_out_s;
  const double out = RampValue(x, shape);
  // rho = off - t: d W_out / dt = -W_out'(rho).
  const double rate_out = -RampSlopeFalling(x, shape) / ramp_out_s;
  return rate_in * out + in * rate_out;
}

double TimeProfile::Settle() const {
  if (!weight.empty()) return weight.front().x().back();
  return ramp_in_s;
}

std::vector<double> TimeProfile::Knots() const {
  std::vector<double> k{0.0};
  if (!weight.empty()) {
    for (double x : weight.front().x()) {
      if (x > 0.0) k.push_back(x);
    }
  } else if (ramp_in_s > 0.0) {
    k.push_back(ramp_in_s);
  }
  return k;
}

std::string TimeProfile::Describe() const {
  if (Identity()) return "none";
  std::string out;
  if (!weight.empty()) out = "weight " + weight.front().Text();
  if (ramp_in_s > 0.0) out = "rampIn=" + FormatNumber(ramp_in_s) + " s";
  if (ramp_out_s > 0.0) out += (out.empty() ? "" : ", ") + std::string("rampOut=") + FormatNumber(ramp_out_s) + " s";
  if (ramp_in_s > 0.0 || ramp_out_s > 0.0) out += std::string(" (") + ToString(shape) + ")";
  return out;
}

}  // namespace accattack
