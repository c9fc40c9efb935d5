#include "attack/activation.h"

#include <algorithm>

#include "util/seeded_hash.h"

namespace accattack {

AttackActivation::AttackActivation(const SensorAttack& attack, const std::string& vehicle,
                                   double depart_time)
    : attack_(&attack) {
  const AttackSchedule& s = attack.schedule();
  if (s.kind() == AttackSchedule::Kind::kRandom) {
    const double u = UniformFromId(static_cast<std::uint64_t>(s.seed), vehicle);
    rng_.seed(static_cast<std::uint64_t>(u * 0x1.0p53));
    std::exponential_distribution<double> off(1.0 / s.mean_off);
    next_switch_ = std::max(attack.window().begin, depart_time) + off(rng_);
  }
}

bool AttackActivation::Update(double t, const std::string& edge, const Observation& truth) {
  const SensorAttack& a = *attack_;
  const AttackSchedule& s = a.schedule();
  switch (s.kind()) {
    case AttackSchedule::Kind::kFixed:
    case AttackSchedule::Kind::kPeriodic:
      return a.ActiveAt(t);
    case AttackSchedule::Kind::kRandom: {
      while (t >= next_switch_) {
        on_ = !on_;
        std::exponential_distribution<double> d(1.0 / (on_ ? s.mean_on : s.mean_off));
        next_switch_ += d(rng_);
      }
      return on_ && a.window().Contains(t);
    }
    case AttackSchedule::Kind::kTriggered: {
      if (!a.window().Contains(t)) return false;
      if (!triggered_at_) {
        const bool fired =
            (!s.trigger_edge.empty() && edge == s.trigger_edge) ||
            (s.trigger_spacing_below >= 0.0 && truth.has_leader && truth.s < s.trigger_spacing_below) ||
            (s.trigger_speed_below >= 0.0 && truth.v < s.trigger_speed_below);
        if (fired) triggered_at_ = t;
      }
      return triggered_at_ && t < *triggered_at_ + s.duration;
    }
  }
  return false;
}

}  // namespace accattack
