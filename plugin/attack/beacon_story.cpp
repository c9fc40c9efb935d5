#include "attack/beacon_story.h"

#include <algorithm>
#include <cmath>

#include "attack/sensor_attack.h"

namespace accattack {

void BeaconStory::Record(long k, bool active, const Observation& sensed, double injection,
                         const AttackClock& clock, double own_accel) {
  while (!entries_.empty() && entries_.front().k < k - horizon_) entries_.pop_front();
  if (!active || !sensed.has_leader) return;
  entries_.push_back({k, sensed, injection, clock, own_accel});
}

const BeaconStory::Entry* BeaconStory::At(long k) const {
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), k,
                                   [](const Entry& e, long key) { return e.k < key; });
  return it != entries_.end() && it->k == k ? &*it : nullptr;
}

void BeaconStory::Falsify(long sent_k, double& speed, double& accel) const {
  const Entry* e = At(sent_k);
  if (e == nullptr) return;
  if (attack_->consistent_beacon_accel()) {
    const double a = accel + attack_->InjectionRate(e->sensed, e->clock, e->own_accel, accel);
    if (std::isfinite(a)) accel = a;
  }
  if (attack_->consistent_beacon_speed()) {
    const double v = speed + e->injection;
    if (std::isfinite(v)) speed = v;
  }
}

V2vInput BeaconStory::Falsify(const V2vInput& fed, const V2vInput& raw, long k, double dt) const {
  if (!raw.received) return fed;
  const long sent_k = k - std::lround(raw.age_s / dt);
  double speed = attack_->consistent_beacon_speed() ? raw.leader_speed : fed.leader_speed;
  double accel = raw.leader_accel;
  Falsify(sent_k, speed, accel);
  V2vInput out = fed;
  out.leader_speed = speed;
  if (attack_->consistent_beacon_accel()) out.leader_accel = accel;
  return out;
}

}  // namespace accattack
