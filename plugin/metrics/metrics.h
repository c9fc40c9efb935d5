#pragma once

#include <map>
#include <string>
#include <vector>

#include "metrics/trajectory.h"

namespace accattack {

// Average speed variation, seed eq. 4.1:
//   ASV = 1 / (N (t2 - t1)) * sum_i integral_{t1}^{t2} |v_i(t) - v*| dt
// over the N named vehicles; the integral uses the trapezoidal rule over each vehicle's
// samples inside [t1, t2]. Throws InvalidInput if a vehicle is unknown, was not recorded over
// the whole window, or t2 <= t1.
double AverageSpeedVariation(const Trajectory& traj, const std::vector<std::string>& vehicles,
                             double t1, double t2, double v_ref);

// The envelope of speeds and accelerations on which VT-Micro's coefficients were fitted.
// Ahn, Rakha, Trani & Van Aerde (2002), "Estimating vehicle fuel consumption and emissions
// based on instantaneous speed and acceleration levels", J. Transp. Eng. 128(2):182-190: the
// ORNL dynamometer data of the fit cover speeds of 0-110 ft/s (0-121 km/h) and accelerations of
// -5 to +12 ft/s^2 (-1.5 to +3.7 m/s^2). Outside it the cubic terms dominate and the rate
// explodes (10^6 mL/s at 20 m/s and -6 m/s^2); a real engine burns about idle fuel when braking
// hard, so inputs outside are clamped to the boundary (and counted by the recorder).
struct FuelEnvelope {
  double speed_max_mps = 110.0 * 0.3048;  // [m/s] 33.53 (121 km/h); in (0, 100]
  double accel_min_mps2 = -5.0 * 0.3048;  // [m/s^2] -1.524; in [-20, 0)
  double accel_max_mps2 = 12.0 * 0.3048;  // [m/s^2] 3.658; in (0, 20]
  // Throws InvalidInput naming the field, value and bound.
  void Validate() const;
  // True if (v, a) lies outside the envelope (v < 0 included) and would be clamped.
  bool Outside(double speed_mps, double accel_mps2) const;
};

// VT-Micro instantaneous fuel rate [L/s], seed eq. 4.2 with the L/M matrices of
// shared/VT-MICRO.md (Ahn et al. 2002). Inputs in SI units; converted to km/h and km/h/s.
// Speed and acceleration are first clamped into `envelope`. The L (u >= 0) and M (u < 0)
// matrices disagree at u = 0 by 1.6 % (1.627 vs 1.654 mL/s at 21 m/s), so
// |a| < kFuelAccelDeadband is taken as cruising (u = 0, matrix L): otherwise round-off noise of
// 1e-13 m/s^2 in a steady state would pick a matrix at random.
inline constexpr double kFuelAccelDeadband = 1e-6;  // [m/s^2]
double VtMicroFuelRate(double speed_mps, double accel_mps2, const FuelEnvelope& envelope = {});
// The published polynomial itself, without the envelope (for tests and for the record).
double VtMicroFuelRatePolynomial(double speed_mps, double accel_mps2);

// Fuel used by one vehicle over its whole series [L]: trapezoidal integral of the VT-Micro rate.
double FuelLitres(const VehicleSeries& series, const FuelEnvelope& envelope = {});

// Smallest recorded speed [m/s].
double MinSpeed(const VehicleSeries& series);

}  // namespace accattack
