#pragma once

#include <optional>
#include <string>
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

// Which ACC vehicles an attack takes, beyond a fixed list of ids (network campaigns).
// At most one selector is set; with none, `vehicles` of the attack are the targets.
struct AttackTargets {
  std::string vtype;   // every ACC vehicle of this vType (at departure)
  double share = -1.0; // in [0, 1]: a seeded share of the ACC fleet (draw from seed and id)
  long count = -1;     // in [0, 1e7]: the first `count` ACC vehicles to depart
  long seed = 0;
};

// When an attack is on inside its window [begin, end). Kinds (exclusive):
//  fixed:      always on in the window;
//  periodic:   on for the first duty*period seconds of every period, counted from begin;
//  random:     alternating off/on periods with exponential durations of mean meanOff/meanOn,
//              seeded per vehicle (seed and vehicle id), starting off at max(begin, departure);
//  triggered:  on for `duration` seconds from the first time the target is on triggerEdge, or
//              its true spacing falls below triggerSpacingBelow, or its speed below
//              triggerSpeedBelow.
struct AttackSchedule {
  double period = 0.0;  // [s], in (0, 1e9] for periodic
  double duty = 1.0;    // (0, 1]
  double mean_on = 0.0;   // [s], in [0.001, 1e9] for random
  double mean_off = 0.0;  // [s], in [0.001, 1e9] for random
  long seed = 0;
  std::string trigger_edge;
  double trigger_spacing_below = -1.0;  // [m], in [0, 10000] when used
  double trigger_speed_below = -1.0;    // [m/s], in [0, 100] when used
  double duration = 0.0;                // [s], in (0, 1e9] for triggered

  enum class Kind { kFixed, kPeriodic, kRandom, kTriggered };
  Kind kind() const {
    if (period > 0.0) return Kind::kPeriodic;
    if (mean_on > 0.0) return Kind::kRandom;
    if (!trigger_edge.empty() || trigger_spacing_below >= 0.0 || trigger_speed_below >= 0.0) {
      return Kind::kTriggered;
    }
    return Kind::kFixed;
  }
};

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
    const auto k = schedule_.kind();
    return k == AttackSchedule::Kind::kFixed || k == AttackSchedule::Kind::kPeriodic;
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
  AttackTargets targets_;
  AttackSchedule schedule_;
};

}  // namespace accattack
