#include "model/actuator.h"

#include <algorithm>

#include "model/validate.h"

namespace accattack {

void ActuatorLimits::Validate() const {
  RequireIn("actuator", "accelMax", accel_max, kAccelRange);
  RequireIn("actuator", "decelMax", decel_max, kAccelRange);
  RequireIn("actuator", "speedMax", speed_max, kPositiveSpeedRange);
}

double SaturateAccel(double a, const ActuatorLimits& lim) {
  return std::clamp(a, -lim.decel_max, lim.accel_max);
}

double NextSpeed(double v, double a, double dt, const ActuatorLimits& lim) {
  return std::clamp(v + SaturateAccel(a, lim) * dt, 0.0, lim.speed_max);
}

}  // namespace accattack
