#pragma once

namespace accattack {

// Actuator limits of a controlled vehicle: the saturation stage after the control law.
// (Paper Section 4: accelerations in [-2.5, 1.4] m/s^2, speeds in [0, 30] m/s.)
struct ActuatorLimits {
  double accel_max = 1.4;  // largest acceleration [m/s^2], in (0, 20]
  double decel_max = 2.5;  // largest deceleration, as a positive number [m/s^2], in (0, 20]
  double speed_max = 30.0; // largest speed [m/s], in (0, 100]
  // First-order engine lag (actuatorLag) [s], in [0, 10]; 0: none (the command is applied).
  double lag_s = 0.0;

  void Validate() const;
};

// Acceleration after saturation: clamp(a, -decel_max, accel_max).
double SaturateAccel(double a, const ActuatorLimits& lim);

// The engine's first-order lag over a step of dt [s] from speed v [m/s] (Plexe's
// FirstOrderLagModel, SUMO's tauEngine): clamp(alpha u + (1 - alpha) last_accel, -decel_max,
// accel_max) with alpha = dt / (lag_s + dt), last_accel the realised acceleration of the last
// step [m/s^2] and u the command as SUMO's CC hands it to its engine: at most accel_max (SUMO's
// maxNextSpeed) and at least -v / dt (no speed below 0), not bounded by decel_max (the engine's
// output is). Without a lag: the saturated command.
double LaggedAccel(double command, double last_accel, double v, double dt,
                   const ActuatorLimits& lim);

// Speed after one explicit Euler step of the saturated acceleration, kept in [0, speed_max]
// (the update SUMO applies to every vehicle, SUMO-NOTES "Imposing an acceleration").
double NextSpeed(double v, double a, double dt, const ActuatorLimits& lim);

}  // namespace accattack
