#pragma once

#include <deque>

#include "attack/profile.h"
#include "model/observation.h"
#include "model/v2v.h"

namespace accattack {

class SensorAttack;

// The coordinated two-channel attack of one vehicle (leaderSpeed="consistent",
// leaderAccel="consistent", issue 33): the beacons it receives from its predecessor tell the
// story its attacked radar tells. A beacon sent at step k_b carries
//   speed' = speed + Delta(k_b),  accel' = accel + dDelta/dt(k_b),
// Delta the radar's relative-speed injection at k_b (perceived dv - sensed dv: 0 while the
// attack was off), its rate along the motion at k_b (SensorAttack::InjectionRate, with the
// beacon's own acceleration as the leader's). So a crosscheck's residual, v + perceived dv
// minus the beacon's speed at its send time, is what it is without the attack, sample for
// sample, and without noise the received speed is v + perceived dv exactly.
// One per attacked vehicle, fed every sample in time order (Record), read by its law's beacon
// and by every link that hears its predecessor (docs/detection.md, "Two channels").
class BeaconStory {
 public:
  // `horizon_steps`: how long a beacon can be in flight or held by the law (latency plus
  // beaconTimeout, in steps): older records are dropped.
  BeaconStory(const SensorAttack& attack, long horizon_steps)
      : attack_(&attack), horizon_(horizon_steps) {}

  // Step k's attack stage: whether the attack was on, the sensed observation, the injection the
  // radar got (perceived dv - sensed dv), the attack's clock and own realised acceleration.
  void Record(long k, bool active, const Observation& sensed, double injection,
              const AttackClock& clock, double own_accel);
  // A beacon sent at step `sent_k`: its speed and acceleration falsified in place (untouched
  // when the attack was off at sent_k). A non-finite result keeps the value.
  void Falsify(long sent_k, double& speed, double& accel) const;
  // The law's beacon at step k (age_s old; steps of dt): `fed` (what the law is fed so far)
  // with the story's offsets of its send step, computed from the received `raw` beacon.
  V2vInput Falsify(const V2vInput& fed, const V2vInput& raw, long k, double dt) const;

 private:
  struct Entry {
    long k = 0;
    Observation sensed;
    double injection = 0.0;
    AttackClock clock;
    double own_accel = 0.0;
  };
  const Entry* At(long k) const;
  const SensorAttack* attack_;
  long horizon_;
  std::deque<Entry> entries_;  // the attack's on steps within the horizon, ascending k
};

}  // namespace accattack
