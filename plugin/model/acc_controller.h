#pragma once

#include <memory>

#include "model/actuator.h"
#include "model/car_following.h"
#include "model/observation.h"
#include "detect/noise.h"

namespace accattack {

class SensorAttack;

// Everything one control step decided, for the recorder.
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

// sensor -> attack -> car-following law -> actuator limits. The same object drives a vehicle
// in SUMO (embedded or TraCI) and in the reference ODE engine.
class AccController {
 public:
  AccController(std::shared_ptr<const CarFollowingLaw> law, ActuatorLimits limits,
                double sensor_range_m);

  // One step of length dt [s] at time t [s]; `attack` may be null (not attacked). The attack
  // is on when its time-only schedule says so (SensorAttack::ActiveAt).
  ControlStep Step(double t, double dt, const Observation& measured,
                   const SensorAttack* attack) const;
  // The same step with the attack's activity decided by the caller (AttackActivation), and
  // the step's sensor noise added to the true spacing and relative speed first.
  // `falsify`, when given, replaces the attack: its offsets are added to the sensed spacing and
  // relative speed (a closed-loop attack set from outside, e.g. by the Python API).
  ControlStep Step(double dt, const Observation& measured, const SensorAttack* attack,
                   bool attack_on, NoiseDraw noise = {}, const NoiseDraw* falsify = nullptr) const;

  const CarFollowingLaw& law() const { return *law_; }
  const ActuatorLimits& limits() const { return limits_; }
  double sensor_range_m() const { return sensor_range_m_; }

 private:
  std::shared_ptr<const CarFollowingLaw> law_;
  ActuatorLimits limits_;
  double sensor_range_m_;
};

}  // namespace accattack
