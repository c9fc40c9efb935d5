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

// VT-Micro instantaneous fuel rate [L/s], seed eq. 4.2 with the L/M matrices of
// shared/VT-MICRO.md (Ahn et al. 2002). Inputs in SI units; converted to km/h and km/h/s.
// The L (u >= 0) and M (u < 0) matrices disagree at u = 0 by 1.6 % (1.627 vs 1.654 mL/s at
// 21 m/s), so |a| < kFuelAccelDeadband is taken as cruising (u = 0, matrix L): otherwise
// round-off noise of 1e-13 m/s^2 in a steady state would pick a matrix at random.
inline constexpr double kFuelAccelDeadband = 1e-6;  // [m/s^2]
double VtMicroFuelRate(double speed_mps, double accel_mps2);

// Fuel used by one vehicle over its whole series [L]: trapezoidal integral of the VT-Micro rate.
double FuelLitres(const VehicleSeries& series);

// Smallest recorded speed [m/s].
double MinSpeed(const VehicleSeries& series);

}  // namespace accattack
