#pragma once

#include "model/acc_controller.h"
#include "model/observation.h"
#include "pipeline/sensor.h"

namespace accattack {

class SensorAttack;

// Everything one control step of an ACC vehicle decided, for the recorder and the detectors.
struct ControlStep {
  Observation truth;      // after the sensor range was applied
  Observation sensed;     // truth plus sensor noise (<noise>): what the attack falsifies
  Observation perceived;  // what the law was fed
  bool attack_active = false;
  bool nonfinite_perceived = false;  // falsified value was NaN/inf: the truth was used instead
  double accel_law = 0.0;      // output of the car-following law [m/s^2]
  double accel_applied = 0.0;  // after the actuator stage [m/s^2]
  double next_speed = 0.0;     // speed to impose for the end of the step [m/s]
};

// One step of length dt [s] of an ACC vehicle: sensor (range, noise) -> attack -> law ->
// actuator. `attack` may be null (not attacked); it is applied when `attack_on`. `falsify`,
// when given, replaces the attack: its offsets are added to the sensed spacing and relative
// speed (a closed-loop attack set from outside, e.g. by the Python API).
ControlStep StepAccVehicle(const AccController& controller, double dt, const Observation& measured,
                           const SensorAttack* attack, bool attack_on, NoiseDraw noise = {},
                           const NoiseDraw* falsify = nullptr);
// The same with the attack on when its time-only schedule says so at t (SensorAttack::ActiveAt).
ControlStep StepAccVehicle(const AccController& controller, double t, double dt,
                           const Observation& measured, const SensorAttack* attack);

}  // namespace accattack
