#include "pipeline/vehicle_pipeline.h"

#include <cmath>

#include "attack/sensor_attack.h"

namespace accattack {

ControlStep StepAccVehicle(const AccController& controller, double t, double dt,
                           const Observation& measured, const SensorAttack* attack) {
  return StepAccVehicle(controller, dt, measured, attack, attack != nullptr && attack->ActiveAt(t));
}

ControlStep StepAccVehicle(const AccController& controller, double dt, const Observation& measured,
                           const SensorAttack* attack, bool attack_on, NoiseDraw noise,
                           const NoiseDraw* falsify) {
  ControlStep out;
  const SensorReading r = Sense(measured, controller.sensor_range_m(), noise);
  out.truth = r.truth;
  out.sensed = r.sensed;
  out.perceived = out.sensed;
  if (falsify != nullptr) {
    out.attack_active = true;
    if (out.sensed.has_leader) {
      const double s = out.sensed.s + falsify->ds;
      const double dv = out.sensed.dv + falsify->ddv;
      if (std::isfinite(s) && std::isfinite(dv)) {
        out.perceived.s = s;
        out.perceived.dv = dv;
      } else {
        out.nonfinite_perceived = true;
      }
    }
  } else if (attack != nullptr && attack_on) {
    out.attack_active = true;
    const Observation falsified = attack->Apply(out.sensed);
    if (std::isfinite(falsified.s) && std::isfinite(falsified.dv)) {
      out.perceived = falsified;
    } else {
      out.nonfinite_perceived = true;  // never let NaN/inf reach the plant
    }
  }
  const ActuatorLimits& lim = controller.limits();
  out.accel_law = controller.law().Accel(out.perceived);
  out.accel_applied = SaturateAccel(out.accel_law, lim);
  out.next_speed = NextSpeed(out.truth.v, out.accel_law, dt, lim);
  return out;
}

}  // namespace accattack
