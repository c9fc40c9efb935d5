#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "attack/expression.h"
#include "model/observation.h"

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
struct PeriodicSchedule {  // on for the first duty*period seconds of every period, from begin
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

// One false-data-injection attack: a decorator on the observation of the vehicles it targets.
class SensorAttack {
 public:
  // g1 is an expression in "s", g2 in "dv"; an absent one leaves that measurement untouched.
  SensorAttack(std::string id, AttackType type, std::optional<Expression> g1,
               std::optional<Expression> g2, TimeWindow window, std::vector<std::string> vehicles);

  // Active at time t, for schedules that depend on time alone (fixed, periodic). Random and
  // triggered schedules need per-vehicle state: see AttackActivation.
  bool ActiveAt(double t) const;
  bool DependsOnTimeOnly() const {
    return std::holds_alternative<FixedSchedule>(schedule_) ||
           std::holds_alternative<PeriodicSchedule>(schedule_);
  }

  // The falsified observation, unconditionally (without a leader the truth passes through).
  Observation Apply(const Observation& truth) const;

  // The observation the attacked controller perceives at time t. Outside the window, or
  // without a leader, the truth passes through unchanged. Values may be non-finite; the
  // controller decides what to do with them.
  Observation Falsify(double t, const Observation& truth) const;

  const std::string& id() const { return id_; }
  AttackType type() const { return type_; }
  const std::optional<Expression>& g1() const { return g1_; }
  const std::optional<Expression>& g2() const { return g2_; }
  const TimeWindow& window() const { return window_; }
  const std::vector<std::string>& vehicles() const { return vehicles_; }
  const AttackTargets& targets() const { return targets_; }
  const AttackSchedule& schedule() const { return schedule_; }
  void SetTargets(const AttackTargets& t) { targets_ = t; }
  void SetSchedule(const AttackSchedule& s) { schedule_ = s; }

 private:
  std::string id_;
  AttackType type_;
  std::optional<Expression> g1_;
  std::optional<Expression> g2_;
  TimeWindow window_;
  std::vector<std::string> vehicles_;
  AttackTargets targets_ = ListedTargets{};
  AttackSchedule schedule_ = FixedSchedule{};
};

}  // namespace accattack
