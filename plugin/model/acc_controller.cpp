#include "model/acc_controller.h"

#include <cmath>

#include "attack/sensor_attack.h"
#include "model/validate.h"

namespace accattack {

AccController::AccController(std::shared_ptr<const CarFollowingLaw> law, ActuatorLimits limits,
                             double sensor_range_m)
    : law_(std::move(law)), limits_(limits), sensor_range_m_(sensor_range_m) {
  limits_.Validate();
  RequirePositive("controller", "sensorRange", sensor_range_m_);
}

ControlStep AccController::Step(double t, double dt, const Observation& measured,
                                const SensorAttack* attack) const {
  return Step(dt, measured, attack, attack != nullptr && attack->ActiveAt(t));
}

ControlStep AccController::Step(double dt, const Observation& measured,
                                const SensorAttack* attack, bool attack_on, NoiseDraw noise,
                                const NoiseDraw* falsify) const {
  ControlStep out;
  out.truth = measured;
  if (out.truth.has_leader && out.truth.s > sensor_range_m_) out.truth.has_leader = false;
  out.sensed = out.truth;
  if (out.sensed.has_leader) {
    out.sensed.s += noise.ds;
    out.sensed.dv += noise.ddv;
  }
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
  out.accel_law = law_->Accel(out.perceived);
  out.accel_applied = SaturateAccel(out.accel_law, limits_);
  out.next_speed = NextSpeed(out.truth.v, out.accel_law, dt, limits_);
  return out;
}

}  // namespace accattack
