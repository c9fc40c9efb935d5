#include "pipeline/vehicle_pipeline.h"

#include <algorithm>
#include <cmath>

#include "attack/sensor_attack.h"
#include "util/error.h"

namespace accattack {

Perception Perceive(const AccController& controller, const Observation& measured, NoiseDraw noise,
                    const SensorAttack* attack, bool attack_on, const NoiseDraw* offsets,
                    const AttackClock& clock, const V2vInput& beacon) {
  Perception out;
  out.v2v = beacon;
  out.v2v_perceived = beacon;
  const SensorReading r = Sense(measured, controller.sensor_range_m(), noise);
  out.truth = r.truth;
  out.sensed = r.sensed;
  out.perceived = out.sensed;
  if (offsets != nullptr) {
    out.attack_active = true;
    if (out.sensed.has_leader) {
      const double s = out.sensed.s + offsets->ds;
      const double dv = out.sensed.dv + offsets->ddv;
      if (std::isfinite(s) && std::isfinite(dv)) {
        out.perceived.s = s;
        out.perceived.dv = dv;
      } else {
        out.nonfinite_perceived = true;
      }
    }
  } else if (attack != nullptr && attack_on) {
    out.attack_active = true;
    out.clock = clock;
    const Observation falsified = attack->Apply(out.sensed, clock);
    if (std::isfinite(falsified.s) && std::isfinite(falsified.dv)) {
      out.perceived = falsified;
    } else {
      out.nonfinite_perceived = true;  // never let NaN/inf reach the plant
    }
    if (attack->FalsifiesV2v()) {
      const V2vInput f = attack->ApplyV2v(beacon, clock);
      if (std::isfinite(f.leader_speed) && std::isfinite(f.leader_accel)) {
        out.v2v_perceived = f;
      } else {
        out.nonfinite_perceived = true;
      }
    }
  }
  return out;
}

Decision Decide(const AccController& own, const Perception& p) { return {&own, p.perceived, {}}; }

ControlStep Control(const Perception& p, const Decision& d, double dt, LawState* state,
                    double own_accel, const VehicleFacts* facts) {
  ControlStep out;
  static_cast<Perception&>(out) = p;
  const ActuatorLimits& lim = d.controller->limits();
  const bool in_run = facts != nullptr && dt > 0.0;
  if (d.accel) {
    out.accel_law = *d.accel;
  } else {
    out.accel_law =
        d.controller->law().Step({d.input, own_accel, p.v2v_perceived, p.platoon_leader}, state);
  }
  out.nonfinite_accel = !std::isfinite(out.accel_law);
  double accel = out.nonfinite_accel ? 0.0 : out.accel_law;  // NaN/inf never reach the plant
  if (in_run && !d.accel) {  // the safe-speed stage
    const double cap = d.controller->law().SafeSpeedCap(d.input, facts->safe);
    if (cap < std::max(0.0, p.truth.v + accel * dt)) {
      out.safe_speed_capped = true;
      accel = (cap - p.truth.v) / dt;
    }
  }
  if (in_run && lim.lag_s > 0.0) accel = LaggedAccel(accel, own_accel, p.truth.v, dt, lim);  // the engine
  out.accel_applied = SaturateAccel(accel, lim);
  out.next_speed = NextSpeed(p.truth.v, accel, dt, lim);
  if (facts != nullptr && dt == 0.0) {  // an integrator's stage: the same floor, as a rate
    out.accel_applied = std::max(out.accel_applied, -facts->safe.emergency_decel);
  }
  if (in_run) {  // the vehicle's emergency brake is the most it can do
    const double floor = std::max(0.0, p.truth.v - facts->safe.emergency_decel * dt);
    if (out.next_speed < floor) {
      out.next_speed = floor;
      out.accel_applied = (floor - p.truth.v) / dt;
    }
  }
  return out;
}

std::string NonFiniteAccelError(double t, const std::string& vehicle, const CarFollowingLaw& law,
                                const ControlStep& c, const Observation& input, double own_accel) {
  const auto num = [](double x) { return FormatNumber(x); };
  std::string msg = "t = " + num(t) + " s: vehicle '" + vehicle + "': its " + law.Name() +
                    " law returned the acceleration " + num(c.accel_law) + " from ";
  msg += input.has_leader ? "s = " + num(input.s) + " m, dv = " + num(input.dv) + " m/s, "
                          : std::string("no leader, ");
  msg += "v = " + num(input.v) + " m/s, own acceleration " + num(own_accel) + " m/s^2";
  if (law.UsesV2v()) {
    const V2vInput& b = c.v2v_perceived;
    msg += b.received ? ", beacon leader speed " + num(b.leader_speed) +
                            " m/s and acceleration " + num(b.leader_accel) + " m/s^2"
                      : std::string(", no beacon");
  }
  if (law.ReadsBeaconsOf(LinkTopology::kPlatoonLeader)) {
    const V2vInput& b = c.platoon_leader;
    msg += b.received ? ", platoon leader's beacon speed " + num(b.leader_speed) +
                            " m/s and acceleration " + num(b.leader_accel) + " m/s^2"
                      : std::string(", no platoon leader's beacon");
  }
  if (c.attack_active) {
    msg += " (under attack; true s = " + num(c.truth.s) + " m, dv = " + num(c.truth.dv) + " m/s)";
  }
  return msg + "; a non-finite acceleration is an error (nonFiniteAccel=\"hold\" on the "
               "<controller> holds the speed instead and counts it; docs/experiments.md)";
}

ControlStep StepAccVehicle(const AccController& controller, double dt, const Observation& measured,
                           const SensorAttack* attack, bool attack_on, NoiseDraw noise,
                           const NoiseDraw* offsets, const AttackClock& clock) {
  const Perception p = Perceive(controller, measured, noise, attack, attack_on, offsets, clock);
  return Control(p, Decide(controller, p), dt);
}

ControlStep StepAccVehicle(const AccController& controller, double t, double dt,
                           const Observation& measured, const SensorAttack* attack) {
  const bool on = attack != nullptr && attack->ActiveAt(t);
  return StepAccVehicle(controller, dt, measured, attack, on, {}, nullptr,
                        on ? attack->ClockAt(t) : AttackClock{});
}

bool InJunctionArea(bool internal_lane, double to_lane_end_m, double speed_mps, double decel_mps2) {
  if (internal_lane) return true;  // inside
  return to_lane_end_m < speed_mps * speed_mps / (2.0 * decel_mps2) + kJunctionAreaMargin;
}

Supervision Supervise(double next_speed, double v, bool supervised, bool near_junction,
                      const NextSignal& signal, const JunctionLimits& limits, double dt) {
  Supervision out;
  out.junction_supervised = !supervised && near_junction;
  out.safe_speed_cap = supervised || near_junction;
  out.speed = JunctionSpeed(next_speed, v, signal, limits, dt);
  out.junction_braking = out.speed < next_speed;
  return out;
}

}  // namespace accattack
