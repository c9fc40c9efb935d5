#include "model/actuator.h"

#include <algorithm>

#include "model/validate.h"

namespace accattack {

void ActuatorLimits::Validate() const {
  RequireIn("actuator", "accelMax", accel_max, kAccelRange);
  RequireIn("actuator", "decelMax", decel_max, kAccelRange);
  RequireIn("actuator", "speedMax", speed_max, kPositiveSpeedRange);
  RequireInRange("actuator", "actuatorLag", lag_s, 0.0, 10.0);
}

double LaggedAccel(double command, double last_accel, double v, double dt,
                   const ActuatorLimits& lim) {
  if (!(lim.lag_s > 0.0)) return SaturateAccel(command, lim);
  const double u = std::clamp(command, -v / dt, lim.accel_max);
  // FirstOrderLagModel::getRealAcceleration: alpha * reqAcceleration + oneMinusAlpha * accel.
  const double alpha = dt / (lim.lag_s + dt);
  return SaturateAccel(alpha * u + (1 - alpha) * last_accel, lim);
}

double SaturateAccel(double a, const ActuatorLimits& lim) {
  return std::clamp(a, -lim.decel_max, lim.accel_max);
}

double NextSpeed(double v, double a, double dt, const ActuatorLimits& lim) {
  return std::clamp(v + SaturateAccel(a, lim) * dt, 0.0, lim.speed_max);
}

}  // namespace accattack
