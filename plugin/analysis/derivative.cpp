#include "analysis/derivative.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/validate.h"
#include "util/error.h"

namespace accattack {

namespace {
constexpr int kMaxRows = 30;
// Ridders' SAFE: stop when the newest diagonal entry is this much worse than the best error.
constexpr double kSafe = 2.0;
}  // namespace

void DerivativeOptions::Validate() const {
  RequirePositive("derivative", "initial_step", initial_step);
  if (!(std::isfinite(step_ratio) && step_ratio > 1.0)) {
    throw InvalidInput("derivative: step_ratio = " + FormatNumber(step_ratio) +
                       ", expected a finite number > 1");
  }
  if (max_rows < 2 || max_rows > kMaxRows) {
    throw InvalidInput("derivative: max_rows = " + std::to_string(max_rows) +
                       ", expected an integer in [2, " + std::to_string(kMaxRows) + "]");
  }
  RequirePositive("derivative", "trust_tolerance", trust_tolerance);
}

DerivativeEstimate Differentiate(const ScalarFunction& f, double x, double lo, double hi,
                                 const DerivativeOptions& opt) {
  DerivativeEstimate est;
  if (!std::isfinite(x) || !(x >= lo && x <= hi)) return est;
  double h = opt.initial_step;
  if (std::isfinite(hi - lo)) h = std::min(h, 0.5 * (hi - lo));
  if (!(h > 0.0)) return est;

  const double room_left = x - lo;
  const double room_right = hi - x;
  int side = 0;
  if (room_left >= h && room_right >= h) {
    side = 0;
  } else if (std::min(room_left, room_right) >= h / 8.0) {
    side = 0;  // close to an end: a smaller central step still fits
    h = std::min(room_left, room_right);
  } else {
    side = room_right >= room_left ? +1 : -1;
    h = std::min(h, std::max(room_left, room_right));
  }
  est.side = side;

  const double fx = side == 0 ? 0.0 : f(x);
  if (side != 0 && !std::isfinite(fx)) return est;
  const auto quotient = [&](double step) {
    if (side == 0) return (f(x + step) - f(x - step)) / (2.0 * step);
    const double d = static_cast<double>(side) * step;
    return (f(x + d) - fx) / d;
  };
  // Central differences have an error series in h^2, h^4, ...; one-sided ones in h, h^2, ...
  const double ratio_power = side == 0 ? opt.step_ratio * opt.step_ratio : opt.step_ratio;

  std::array<std::array<double, kMaxRows>, kMaxRows> a{};
  a[0][0] = quotient(h);
  if (!std::isfinite(a[0][0])) return est;
  double best = a[0][0];
  double err = std::numeric_limits<double>::infinity();
  for (int i = 1; i < opt.max_rows; ++i) {
    h /= opt.step_ratio;
    a[0][i] = quotient(h);
    if (!std::isfinite(a[0][i])) break;
    double fac = ratio_power;
    for (int j = 1; j <= i; ++j) {
      a[j][i] = (a[j - 1][i] * fac - a[j - 1][i - 1]) / (fac - 1.0);
      fac *= ratio_power;
      const double errt =
          std::max(std::abs(a[j][i] - a[j - 1][i]), std::abs(a[j][i] - a[j - 1][i - 1]));
      if (errt <= err) {
        err = errt;
        best = a[j][i];
      }
    }
    if (std::abs(a[i][i] - a[i - 1][i - 1]) >= kSafe * err) break;
  }
  if (!std::isfinite(best) || !std::isfinite(err)) {
    est.value = std::isfinite(best) ? best : est.value;
    return est;
  }
  est.value = best;
  est.error = err;
  est.trusted = err <= opt.trust_tolerance * std::max(1.0, std::abs(best));
  return est;
}

}  // namespace accattack
