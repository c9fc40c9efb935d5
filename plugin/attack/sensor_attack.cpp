#include "attack/sensor_attack.h"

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
double Apply(AttackType type, const std::optional<Expression>& g, double x) {
  if (!g) return x;
  const double gx = (*g)(x);
  return type == AttackType::kAdditive ? x + gx : x * gx;
}
}  // namespace

Observation SensorAttack::Falsify(double t, const Observation& truth) const {
  if (!ActiveAt(t) || !truth.has_leader) return truth;
  Observation perceived = truth;
  perceived.s = Apply(type_, g1_, truth.s);
  perceived.dv = Apply(type_, g2_, truth.dv);
  return perceived;
}

}  // namespace accattack
