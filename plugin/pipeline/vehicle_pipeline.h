#pragma once

#include <optional>

#include "attack/profile.h"
#include "model/acc_controller.h"
#include "model/junction.h"
#include "model/observation.h"
#include "pipeline/sensor.h"

namespace accattack {

class SensorAttack;

// One ACC vehicle's step, as named stages (STYLE.md 12):
//   sensor (range, noise) -> attack -> [detectors observe] -> decide -> law -> actuator
//   -> supervisor.
// The run session calls them in this order for every driven vehicle; the detectors are the
// session's (detect/), the rest lives here, each a pure function of its inputs.

// What the vehicle perceives at one step: the sensor stage and the attack stage.
struct Perception {
  Observation truth;      // after the sensor range was applied
  Observation sensed;     // truth plus sensor noise (<noise>): what the attack falsifies
  Observation perceived;  // what the law will be fed (unless the decision stage says otherwise)
  bool attack_active = false;
  bool nonfinite_perceived = false;  // falsified value was NaN/inf: the sensed one was used
  AttackClock clock;  // where the active attack is in its on-interval (its time profile)
  // The second channel (cooperative laws only): the leader's beacon as received, and as the
  // law will be fed it (falsified by an active leaderSpeed/leaderAccel attack).
  V2vInput v2v;
  V2vInput v2v_perceived;
  // The platoon leader's beacon as received (a law that reads it: CarFollowingLaw::
  // ReadsBeaconsOf); the run session sets it from the V2V channel. No value attack falsifies it.
  V2vInput platoon_leader;
};

// Sensor and attack stages. `attack` (may be null) is applied when `attack_on`, at `clock` of
// its on-interval (the time since its onset for this vehicle and until its switch-off:
// AttackActivation::Clock); `offsets`, when given, replace it: they are added to the sensed
// spacing and relative speed (a closed-loop attack set from outside, e.g. by the Python API).
// `beacon` is what the V2V stage received this step (not received: no beacon). NaN/inf never
// reach the law.
Perception Perceive(const AccController& controller, const Observation& measured, NoiseDraw noise,
                    const SensorAttack* attack, bool attack_on, const NoiseDraw* offsets = nullptr,
                    const AttackClock& clock = AttackClock{}, const V2vInput& beacon = V2vInput{});

// The decision stage: which controller drives the vehicle this step and what it is fed.
// Without mitigation it is always the vehicle's own controller on what it perceives; with a
// <mitigation>, Decide(own, p, in, state) of pipeline/mitigation.h switches to a fallback on
// the detectors' alarms.
struct Decision {
  const AccController* controller = nullptr;
  Observation input;
  // Set by a fallback that commands an acceleration itself (the brake manoeuvre) instead of
  // the law [m/s^2]; the controller's actuator stage still applies.
  std::optional<double> accel;
};
Decision Decide(const AccController& own, const Perception& p);

// Everything one control step of an ACC vehicle decided, for the recorder and the detectors.
struct ControlStep : Perception {
  double accel_law = 0.0;      // output of the car-following law [m/s^2] (may be NaN/inf)
  double accel_applied = 0.0;  // after the safe-speed and actuator stages [m/s^2]
  double next_speed = 0.0;     // speed to impose for the end of the step [m/s]
  bool safe_speed_capped = false;  // the law's own safe-speed cap lowered the next speed
  // The law's acceleration was NaN or infinite: the actuator stage got 0 (the speed is held),
  // and the run session applies the controller's NonFiniteAccel rule (NonFiniteAccelError).
  bool nonfinite_accel = false;
};

// What the safe-speed and actuator stages know of the vehicle beyond its controller: its
// vType's decel and emergencyDecel, its leader's decel, the step.
struct VehicleFacts {
  SafeSpeedFacts safe;
};

// Law, safe-speed and actuator stages over a step of dt [s] from own speed p.truth.v. The law
// reads d.input, the perceived beacon and `own_accel` (the vehicle's realised acceleration over
// the last step [m/s^2]) and updates `state` (its modes' hysteresis, CarFollowingLaw::NewState;
// one per vehicle). Without a state it is evaluated as a following vehicle's (gap-law memory)
// and nothing is kept.
// With `facts` and dt > 0 (a vehicle in a run, not an integrator's stage):
// - the safe-speed stage: the next speed is at most the law's own cap
//   (CarFollowingLaw::SafeSpeedCap on d.input: SUMO's followSpeed override for ACC/CACC with
//   sumoSemantics), as SUMO applies it before finalizeSpeed's limits; a fallback's commanded
//   acceleration (d.accel) is not capped;
// - the actuator stage never brakes beyond the vType's emergencyDecel (SUMO's finalizeSpeed
//   holds its own vehicles there), whatever decelMax or the speedMax clamp would ask.
// With `facts` and dt = 0 (an integrator's stage), the applied acceleration is at least
// -emergencyDecel: the actuator stage's floor as a rate.
// A non-finite acceleration of the law never reaches the safe-speed or actuator stage: they get 0.
ControlStep Control(const Perception& p, const Decision& d, double dt, LawState* state = nullptr,
                    double own_accel = 0.0, const VehicleFacts* facts = nullptr);

// The message of a step whose law returned a non-finite acceleration (nonFiniteAccel="error",
// the default): time t [s], the vehicle, its law and every input the law read (`input`: s, dv,
// v; `own_accel`; the perceived beacon of a law that reads beacons). Every engine reports it
// alike (the run session throws it as a SimulationError: exit 3).
std::string NonFiniteAccelError(double t, const std::string& vehicle, const CarFollowingLaw& law,
                                const ControlStep& c, const Observation& input, double own_accel);

// Sensor -> attack -> decide -> law -> actuator in one call (no detectors): what an integrator
// evaluates between samples, and the tests.
ControlStep StepAccVehicle(const AccController& controller, double dt, const Observation& measured,
                           const SensorAttack* attack, bool attack_on, NoiseDraw noise = {},
                           const NoiseDraw* offsets = nullptr,
                           const AttackClock& clock = AttackClock{});
// The same with the attack on when its time-only schedule says so at t (SensorAttack::ActiveAt),
// at its clock for a vehicle present since the window began (SensorAttack::ClockAt).
ControlStep StepAccVehicle(const AccController& controller, double t, double dt,
                           const Observation& measured, const SensorAttack* attack);

// The supervisor stage on roads with junctions (SUMO engine).
// An unsupervised controlled vehicle near or inside an intersection gets SUMO's safe speed
// too: SUMO's right-of-way model lets foes decide on the approach speed and arrival time a
// vehicle announces, so one that then speeds up into the junction at its own law's pace meets
// them inside (seen on the grid: OVRV alone had junction collisions with foes). "Near" is
// within the distance it needs to stop at its vType's decel plus kJunctionAreaMargin [m].
inline constexpr double kJunctionAreaMargin = 10.0;
bool InJunctionArea(bool internal_lane, double to_lane_end_m, double speed_mps, double decel_mps2);

// What the supervisor stage commands.
struct Supervision {
  double speed = 0.0;             // [m/s] for the end of the step
  bool safe_speed_cap = false;    // SUMO's safe speed caps it (supervisor="sumo", or near a junction)
  bool junction_braking = false;  // the junction stage braked for a signal
  bool junction_supervised = false;  // unsupervised, but near a junction
};
// `supervised`: the controller has supervisor="sumo". The junction stage brakes for a red or
// yellow signal ahead (model/junction.h).
Supervision Supervise(double next_speed, double v, bool supervised, bool near_junction,
                      const NextSignal& signal, const JunctionLimits& limits, double dt);

}  // namespace accattack
