#include "attack/sensor_attack.h"

#include <cmath>

namespace accattack {

const char* ToString(AttackType type) {
  return type == AttackType::kAdditive ? "additive" : "multiplicative";
}

SensorAttack::SensorAttack(std::string id, AttackType type, std::optional<Expression> g1,
                           std::optional<Expression> g2, TimeWindow window,
                           std::vector<std::string> vehicles)
    : id_(std::move(id)),
      type_(type),
      g1_(std::move(g1)),
      g2_(std::move(g2)),
      window_(window),
      vehicles_(std::move(vehicles)) {}

namespace {
double Falsified(AttackType type, const std::optional<Expression>& g, double x) {
  if (!g) return x;
  const double gx = (*g)(x);
  return type == AttackType::kAdditive ? x + gx : x * gx;
}
}  // namespace

bool SensorAttack::ActiveAt(double t) const {
  if (!window_.Contains(t)) return false;
  switch (schedule_.kind()) {
    case AttackSchedule::Kind::kFixed:
      return true;
    case AttackSchedule::Kind::kPeriodic: {
      const double phase = std::fmod(t - window_.begin, schedule_.period);
      // A tolerance of a nanosecond keeps samples on the period grid on the right side.
      return phase < schedule_.duty * schedule_.period - 1e-9;
    }
    default:
      return false;  // decided per vehicle (AttackActivation)
  }
}

Observation SensorAttack::Falsify(double t, const Observation& truth) const {
  if (!ActiveAt(t)) return truth;
  return Apply(truth);
}

Observation SensorAttack::Apply(const Observation& truth) const {
  if (!truth.has_leader) return truth;
  Observation perceived = truth;
  perceived.s = Falsified(type_, g1_, truth.s);
  perceived.dv = Falsified(type_, g2_, truth.dv);
  return perceived;
}

}  // namespace accattack
