#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "attack/expression.h"
#include "attack/message_attack.h"
#include "attack/profile.h"
#include "model/observation.h"
#include "model/v2v.h"

namespace accattack {

// How the attack functions combine with the true measurement.
enum class AttackType {
  kAdditive,        // seed eq. 3.1/3.3: s' = s + g1(s), dv' = dv + g2(dv)
  kMultiplicative,  // seed eq. 3.20:    s' = s * g1(s), dv' = dv * g2(dv)
};

const char* ToString(AttackType type);

// Half-open activity window [begin, end) in simulation time [s].
struct TimeWindow {
  double begin = 0.0;  // [s], finite; in an attack file in [0, 1e9]
  double end = 0.0;    // [s], > begin; in an attack file <= 1e9, or absent (infinity)
  bool Contains(double t) const { return t >= begin && t < end; }
};

// Which ACC vehicles an attack takes: exactly one selector, each its own type.
struct ListedTargets {};  // the attack's vehicles(), by id
struct VTypeTargets {     // every ACC vehicle of this vType (at departure)
  std::string vtype;
};
struct ShareTargets {     // a seeded share of the ACC fleet (the draw depends on seed and id)
  double share = 0.0;     // [0, 1]
  long seed = 0;
};
struct CountTargets {     // the first `count` ACC vehicles to depart
  long count = 0;         // >= 0
};
using AttackTargets = std::variant<ListedTargets, VTypeTargets, ShareTargets, CountTargets>;

// When an attack is on inside its window [begin, end). Kinds (exclusive), each its own type:
struct FixedSchedule {};  // always on in the window
// On for the first duty*period seconds of every period, from begin: [begin + k period,
// begin + (k + duty) period). A sample within 1e-9 s of either end counts as on it (sample
// times drift by rounding: 51.0 reached in 0.1 s steps is 50.99999999999999).
struct PeriodicSchedule {
  double period = 1.0;  // [s], > 0
  double duty = 1.0;    // (0, 1]
};
// Alternating off/on periods with exponential durations of mean meanOff/meanOn, seeded per
// vehicle (seed and vehicle id), starting off at max(begin, departure).
struct RandomSchedule {
  double mean_on = 1.0;   // [s], > 0
  double mean_off = 1.0;  // [s], > 0
  long seed = 0;
};
// On for `duration` seconds from the first time the target is on triggerEdge, or its true
// spacing falls below triggerSpacingBelow, or its speed below triggerSpeedBelow (at least one).
struct TriggeredSchedule {
  std::optional<std::string> edge;
  std::optional<double> spacing_below_m;  // [m], >= 0
  std::optional<double> speed_below_mps;  // [m/s], >= 0
  double duration_s = 1.0;                // [s], > 0
};
using AttackSchedule =
    std::variant<FixedSchedule, PeriodicSchedule, RandomSchedule, TriggeredSchedule>;

// Which measurement an attack function falsifies.
enum class Measurement { kSpacing, kRelativeSpeed };

// One false-data-injection attack: a decorator on the observation of the vehicles it targets.
// At a fixed instant of its profile it is of the paper's form (seed eq. 3.3 / 3.20); over its
// on-interval a time profile w fades it in and out (perceived = sensed + w (falsified - sensed)),
// its functions may read s, dv, v and the time since onset tau, and a consistent pair makes the
// perceived relative speed the time derivative of the perceived spacing.
class SensorAttack {
 public:
  // g1 is a function of "s", g2 of "dv" (each may read the other variables, see Expression);
  // an absent one leaves that measurement untouched.
  SensorAttack(std::string id, AttackType type, std::optional<Expression> g1,
               std::optional<Expression> g2, TimeWindow window, std::vector<std::string> vehicles);

  // Active at time t, for schedules that depend on time alone (fixed, periodic). Random and
  // triggered schedules need per-vehicle state: see AttackActivation.
  bool ActiveAt(double t) const;
  bool DependsOnTimeOnly() const {
    return std::holds_alternative<FixedSchedule>(schedule_) ||
           std::holds_alternative<PeriodicSchedule>(schedule_);
  }
  // For a time-only schedule active at t: where t lies in its on-interval, for a vehicle present
  // since the window began (AttackActivation knows each vehicle's own onset).
  AttackClock ClockAt(double t) const;
  // The longest an on-interval of this attack can last [s]: the window's length, or less with
  // a periodic (duty period) or triggered (duration) schedule; +inf without a window end. At
  // profile time tau a vehicle's clock has rho <= this - tau (equal for a vehicle present from
  // the on-interval's start), so its weight is at most w(tau, this - tau).
  double LongestOnInterval() const;

  // The second channel (issue 23, docs/laws.md "V2V"): the leader's beacon as a cooperative
  // law (CACC) receives it. g3 is a function of "vl" (the beacon's leader speed), g4 of "al"
  // (its acceleration), each of its own field only, combined like g1, g2 (vl + g3 or vl g3)
  // and weighted by the same time profile. An absent one leaves that field untouched.
  void SetV2v(std::optional<Expression> g3, std::optional<Expression> g4);
  const std::optional<Expression>& g3() const { return g3_; }
  const std::optional<Expression>& g4() const { return g4_; }
  bool FalsifiesRadar() const { return g1_.has_value() || g2_.has_value() || consistent_; }
  bool FalsifiesV2v() const { return g3_.has_value() || g4_.has_value(); }
  // leaderSpeed="consistent", leaderAccel="consistent" (issue 33, the coordinated two-channel
  // attack): the beacons the vehicle receives from its predecessor tell the radar's story. A
  // beacon sent at step k_b gets the radar's relative-speed injection of that step added to its
  // speed, Delta(k_b) = perceived dv - sensed dv (RelativeSpeedInjection), and its time
  // derivative to its acceleration (InjectionRate), so v + perceived dv - received speed is what
  // it would be without the attack (attack/beacon_story.h applies it). Throws InvalidInput
  // unless the attack falsifies the relative speed (relativeSpeed, relativeSpeedTable or
  // "consistent") and has no message attack.
  void SetConsistentBeacon(bool speed, bool accel);
  bool consistent_beacon_speed() const { return beacon_speed_consistent_; }
  bool consistent_beacon_accel() const { return beacon_accel_consistent_; }
  bool FollowsRadarOnBeacon() const { return beacon_speed_consistent_ || beacon_accel_consistent_; }
  // Delta: the relative-speed injection at a sensed observation, Apply(sensed, clock).dv -
  // sensed.dv (0 without a leader).
  double RelativeSpeedInjection(const Observation& sensed, const AttackClock& clock) const;
  // d Delta / dt along the motion at a sensed observation: ds/dt = dv, d dv/dt = al - a,
  // dv_own/dt = a, d tau/dt = 1 (own realised acceleration a, the leader's al), a central
  // difference over 1e-3 s (one-sided within 2e-3 s of the onset).
  double InjectionRate(const Observation& sensed, const AttackClock& clock, double own_accel,
                       double leader_accel) const;
  // A message attack on the receiver's law links (delay, ...: attack/message_attack.h), applied
  // by the channel stage (channel/message_stage.h); none: the beacons pass as the radio sends.
  void SetMessage(std::optional<MessageAttack> m) { message_ = m; }
  const std::optional<MessageAttack>& message() const { return message_; }
  // The falsified beacon, unconditionally (a beacon not received passes through), at `clock`.
  V2vInput ApplyV2v(const V2vInput& received, const AttackClock& clock = AttackClock{}) const;
  // g3 (leader_speed) or g4 at `clock` in the paper's form, as Effective does for g1, g2: G = w g
  // (additive), 1 + w (g - 1) (multiplicative), exactly g when w = 1. nullopt when absent.
  std::optional<Expression> EffectiveV2v(bool leader_speed, const AttackClock& clock) const;

  // The falsified observation, unconditionally (without a leader the truth passes through), at
  // `clock` of the on-interval (the default: steady, tau = rho = +inf).
  Observation Apply(const Observation& sensed, const AttackClock& clock = AttackClock{}) const;

  // The observation the attacked controller perceives at time t (time-only schedules, clock of
  // ClockAt). Outside the window, or without a leader, the truth passes through unchanged.
  // Values may be non-finite; the controller decides what to do with them.
  Observation Falsify(double t, const Observation& truth) const;

  // The attack at one instant in the paper's form: the perceived measurement `which` is
  // x + G(x) (additive) or x G(x) (multiplicative) with G a function of that one measurement x,
  // the other measurements at `at` and the clock fixed. G = w g (additive), 1 + w (g - 1)
  // (multiplicative), exactly g when w = 1; for the consistent pair's relative speed
  // G(dv) = w' A + w (A_s dv + A_tau) with A = g1 at (at.s, tau). Tables stay tables (exact
  // slopes). nullopt when the measurement is not falsified.
  std::optional<Expression> Effective(Measurement which, const AttackClock& clock,
                                      const Observation& at) const;

  // The perceived relative speed of the consistent pair at a sensed observation: dv + d/dt of
  // the injection w(t) A(s, tau), A = g1 (additive): dv + w' A + w (dA/ds dv + dA/dtau), with
  // ds/dt = dv and one-sided table slopes along the motion (dv >= 0: the right one).
  double ConsistentRelativeSpeed(const Observation& sensed, const AttackClock& clock) const;

  const std::string& id() const { return id_; }
  AttackType type() const { return type_; }
  const std::optional<Expression>& g1() const { return g1_; }
  const std::optional<Expression>& g2() const { return g2_; }
  const TimeWindow& window() const { return window_; }
  const std::vector<std::string>& vehicles() const { return vehicles_; }
  const AttackTargets& targets() const { return targets_; }
  const AttackSchedule& schedule() const { return schedule_; }
  const TimeProfile& profile() const { return profile_; }
  // relativeSpeed="consistent" (additive attacks with a g1 of s and tau only).
  bool consistent() const { return consistent_; }
  void SetTargets(const AttackTargets& t) { targets_ = t; }
  void SetSchedule(const AttackSchedule& s) { schedule_ = s; }
  // Throws InvalidInput for an invalid profile.
  void SetProfile(TimeProfile p);
  // Throws InvalidInput unless additive with a g1 that reads s and tau only, and no g2.
  void SetConsistent(bool on);

  // The paper's form at every instant: no profile, no consistent pair, g1(s) and g2(dv) only.
  bool Plain() const;
  // The functions or the profile change with the time since onset.
  bool TimeVarying() const;
  // A perceived measurement depends on the other measurement or on own speed (the attacked
  // law's partials then have cross terms, see analysis/linearization.h).
  bool CrossCoupled() const;
  // Which measurement variables a perceived measurement reads besides its own (for the check).
  std::vector<std::string> OtherVariables(Measurement which) const;
  // "g1 = -0.9*s, g2 = consistent, rampIn=20 s (smooth)": for outputs.
  std::string Describe() const;

 private:
  std::string id_;
  AttackType type_;
  std::optional<Expression> g1_;
  std::optional<Expression> g2_;
  std::optional<Expression> g3_;  // leaderSpeed (V2V)
  std::optional<Expression> g4_;  // leaderAccel (V2V)
  std::optional<MessageAttack> message_;
  TimeWindow window_;
  std::vector<std::string> vehicles_;
  AttackTargets targets_ = ListedTargets{};
  AttackSchedule schedule_ = FixedSchedule{};
  TimeProfile profile_;
  bool consistent_ = false;
  bool beacon_speed_consistent_ = false;  // leaderSpeed="consistent"
  bool beacon_accel_consistent_ = false;  // leaderAccel="consistent"
};

// d g / d `variable` at p: a table's exact slope on `side` (+1 right, -1 left) in its own
// variable (0 in the others), 0 for a variable g does not read, else a second-order central
// difference (one-sided forward for s and tau near 0, where g may not be defined below).
double AttackPartial(const Expression& g, const std::string& variable, const AttackPoint& p,
                     int side = +1);

}  // namespace accattack
