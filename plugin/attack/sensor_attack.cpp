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
  if (std::holds_alternative<FixedSchedule>(schedule_)) return true;
  if (const auto* p = std::get_if<PeriodicSchedule>(&schedule_)) {
    const double phase = std::fmod(t - window_.begin, p->period);
    // A tolerance of a nanosecond keeps samples on the period grid on the right side.
    return phase < p->duty * p->period - 1e-9;
  }
  return false;  // decided per vehicle (AttackActivation)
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
