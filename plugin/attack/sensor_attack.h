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
  double begin = 0.0;  // [s], finite
  double end = 0.0;    // [s], > begin
  bool Contains(double t) const { return t >= begin && t < end; }
};

// One false-data-injection attack: a decorator on the observation of the vehicles it targets.
class SensorAttack {
 public:
  // g1 is an expression in "s", g2 in "dv"; an absent one leaves that measurement untouched.
  SensorAttack(std::string id, AttackType type, std::optional<Expression> g1,
               std::optional<Expression> g2, TimeWindow window, std::vector<std::string> vehicles);

  bool ActiveAt(double t) const { return window_.Contains(t); }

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

 private:
  std::string id_;
  AttackType type_;
  std::optional<Expression> g1_;
  std::optional<Expression> g2_;
  TimeWindow window_;
  std::vector<std::string> vehicles_;
};

}  // namespace accattack
