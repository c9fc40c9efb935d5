#include "attack/activation.h"

#include <algorithm>

#include "util/seeded_hash.h"

namespace accattack {

AttackActivation::AttackActivation(const SensorAttack& attack, const std::string& vehicle,
                                   double depart_time)
    : attack_(&attack) {
  if (const auto* r = std::get_if<RandomSchedule>(&attack.schedule())) {
    const double u = UniformFromId(static_cast<std::uint64_t>(r->seed), vehicle);
    rng_.seed(static_cast<std::uint64_t>(u * 0x1.0p53));
    std::exponential_distribution<double> off(1.0 / r->mean_off);
    next_switch_ = std::max(attack.window().begin, depart_time) + off(rng_);
  }
}

bool AttackActivation::Track(bool on, double t) {
  if (on && !was_on_) {
    onset_ = t;
    const SensorAttack& a = *attack_;
    const double end = a.window().end;
    if (a.DependsOnTimeOnly()) {
      off_at_ = a.ClockAt(t).until_off + t;
    } else if (std::holds_alternative<RandomSchedule>(a.schedule())) {
      off_at_ = std::min(next_switch_, end);
    } else {
      off_at_ = std::min(*triggered_at_ + std::get<TriggeredSchedule>(a.schedule()).duration_s, end);
    }
  }
  was_on_ = on;
  return on;
}

AttackClock AttackActivation::Clock(double t) const {
  return {std::max(0.0, t - onset_), std::max(0.0, off_at_ - t)};
}

bool AttackActivation::Update(double t, const std::string& edge, const Observation& truth) {
  const SensorAttack& a = *attack_;
  if (a.DependsOnTimeOnly()) return Track(a.ActiveAt(t), t);
  if (const auto* r = std::get_if<RandomSchedule>(&a.schedule())) {
    while (t >= next_switch_) {
      on_ = !on_;
      std::exponential_distribution<double> d(1.0 / (on_ ? r->mean_on : r->mean_off));
      next_switch_ += d(rng_);
    }
    return Track(on_ && a.window().Contains(t), t);
  }
  const auto& tr = std::get<TriggeredSchedule>(a.schedule());
  if (!a.window().Contains(t)) return Track(false, t);
  if (!triggered_at_) {
    const bool fired = (tr.edge && edge == *tr.edge) ||
                       (tr.spacing_below_m && truth.has_leader && truth.s < *tr.spacing_below_m) ||
                       (tr.speed_below_mps && truth.v < *tr.speed_below_mps);
    if (fired) triggered_at_ = t;
  }
  return Track(triggered_at_ && t < *triggered_at_ + tr.duration_s, t);
}

}  // namespace accattack
