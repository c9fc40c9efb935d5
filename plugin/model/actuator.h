#pragma once

namespace accattack {

// Actuator limits of a controlled vehicle: the saturation stage after the control law.
// (Paper Section 4: accelerations in [-2.5, 1.4] m/s^2, speeds in [0, 30] m/s.)
struct ActuatorLimits {
  double accel_max = 1.4;  // largest acceleration [m/s^2], in (0, 20]
  double decel_max = 2.5;  // largest deceleration, as a positive number [m/s^2], in (0, 20]
  double speed_max = 30.0; // largest speed [m/s], in (0, 100]

  void Validate() const;
};

// Acceleration after saturation: clamp(a, -decel_max, accel_max).
double SaturateAccel(double a, const ActuatorLimits& lim);

// Speed after one explicit Euler step of the saturated acceleration, kept in [0, speed_max]
// (the update SUMO applies to every vehicle, SUMO-NOTES "Imposing an acceleration").
double NextSpeed(double v, double a, double dt, const ActuatorLimits& lim);

}  // namespace accattack
