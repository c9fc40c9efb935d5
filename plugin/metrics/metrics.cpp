#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>

#include "model/validate.h"
#include "util/error.h"

namespace accattack {
namespace {

// Row p = power of speed (km/h), column q = power of acceleration (km/h/s).
constexpr double kL[4][4] = {
    {-7.73452, 0.22946, -0.00561, 9.773e-05},
    {0.02799, 0.0068, -7.7221e-04, 8.38e-06},
    {-2.228e-04, -4.402e-05, 7.90e-07, 8.17e-07},
    {1.09e-06, 4.80e-08, 3.27e-08, -7.79e-09},
};
constexpr double kM[4][4] = {
    {-7.73452, -0.01799, -0.00427, 1.8829e-04},
    {0.02804, 0.00772, 8.3744e-04, -3.387e-05},
    {-2.1988e-04, -5.219e-05, -7.44e-06, 2.77e-07},
    {1.08e-06, 2.47e-07, 4.87e-08, 3.79e-10},
};
constexpr double kMpsToKmh = 3.6;

}  // namespace

void FuelEnvelope::Validate() const {
  const auto require = [](const char* field, double x, const ValueRange& r, const char* what) {
    if (!r.Contains(x)) {
      throw InvalidInput(std::string("fuel envelope ") + field + "=" + FormatNumber(x) +
                         ", expected a finite " + what + " " + r.Text());
    }
  };
  require("speedMax", speed_max_mps, kPositiveSpeedRange, "speed");
  require("accelMin", accel_min_mps2, {-20.0, 0.0, false, true, "m/s^2"}, "acceleration");
  require("accelMax", accel_max_mps2, kAccelRange, "acceleration");
}

bool FuelEnvelope::Outside(double speed_mps, double accel_mps2) const {
  return !(speed_mps >= 0.0 && speed_mps <= speed_max_mps && accel_mps2 >= accel_min_mps2 &&
           accel_mps2 <= accel_max_mps2);
}

double VtMicroFuelRatePolynomial(double speed_mps, double accel_mps2) {
  const double v = speed_mps * kMpsToKmh;
  const double u = std::abs(accel_mps2) < kFuelAccelDeadband ? 0.0 : accel_mps2 * kMpsToKmh;
  const auto& k = (u >= 0.0) ? kL : kM;
  double exponent = 0.0;
  double vp = 1.0;
  for (int p = 0; p < 4; ++p) {
    double uq = 1.0;
    for (int q = 0; q < 4; ++q) {
      exponent += k[p][q] * vp * uq;
      uq *= u;
    }
    vp *= v;
  }
  return std::exp(exponent);
}

double VtMicroFuelRate(double speed_mps, double accel_mps2, const FuelEnvelope& envelope) {
  // NaN compares false both ways and would pass std::clamp through; such a sample has no
  // meaning, so it is taken as standing still.
  const double v = std::isnan(speed_mps) ? 0.0 : std::clamp(speed_mps, 0.0, envelope.speed_max_mps);
  const double a = std::isnan(accel_mps2)
                       ? 0.0
                       : std::clamp(accel_mps2, envelope.accel_min_mps2, envelope.accel_max_mps2);
  return VtMicroFuelRatePolynomial(v, a);
}

double FuelLitres(const VehicleSeries& series, const FuelEnvelope& envelope) {
  double total = 0.0;
  for (size_t k = 1; k < series.t.size(); ++k) {
    const double dt = series.t[k] - series.t[k - 1];
    total += 0.5 * dt *
             (VtMicroFuelRate(series.v[k - 1], series.accel[k - 1], envelope) +
              VtMicroFuelRate(series.v[k], series.accel[k], envelope));
  }
  return total;
}

double MinSpeed(const VehicleSeries& series) {
  if (series.v.empty()) return NAN;
  return *std::min_element(series.v.begin(), series.v.end());
}

double AverageSpeedVariation(const Trajectory& traj, const std::vector<std::string>& vehicles,
                             double t1, double t2, double v_ref) {
  if (!(t2 > t1)) {
    throw InvalidInput("ASV window: end " + FormatNumber(t2) + " must be greater than begin " +
                       FormatNumber(t1));
  }
  if (vehicles.empty()) throw InvalidInput("ASV needs at least one vehicle");
  // Samples within a millionth of a step of the window edges count as inside.
  const double eps = 1e-9 * std::max(1.0, std::abs(t2));
  double sum = 0.0;
  for (const auto& id : vehicles) {
    const auto it = traj.vehicles.find(id);
    if (it == traj.vehicles.end()) throw InvalidInput("ASV vehicle '" + id + "' was never recorded");
    const VehicleSeries& s = it->second;
    double integral = 0.0;
    int used = 0;
    for (size_t k = 0; k < s.t.size(); ++k) {
      if (s.t[k] < t1 - eps || s.t[k] > t2 + eps) continue;
      if (used > 0 && s.t[k - 1] >= t1 - eps) {
        integral += 0.5 * (s.t[k] - s.t[k - 1]) *
                    (std::abs(s.v[k] - v_ref) + std::abs(s.v[k - 1] - v_ref));
      }
      ++used;
    }
    if (used < 2 || s.t.front() > t1 + eps || s.t.back() < t2 - eps) {
      throw InvalidInput("ASV vehicle '" + id + "' was not recorded over the whole window [" +
                         FormatNumber(t1) + ", " + FormatNumber(t2) + "] s");
    }
    sum += integral;
  }
  return sum / (static_cast<double>(vehicles.size()) * (t2 - t1));
}

}  // namespace accattack
