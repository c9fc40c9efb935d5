#pragma once

#include <limits>
#include <optional>
#include <random>
#include <string>

#include "attack/sensor_attack.h"
#include "model/observation.h"

namespace accattack {

// The on/off state of one attack on one vehicle over a run (AttackSchedule). Deterministic:
// random schedules draw from a generator seeded by the attack's seed and the vehicle id.
class AttackActivation {
 public:
  AttackActivation(const SensorAttack& attack, const std::string& vehicle, double depart_time);

  // Is the attack on at time t, given where the vehicle is and what its sensors truly see?
  // Call once per step with increasing t.
  bool Update(double t, const std::string& edge, const Observation& truth);

  // Where t (the instant of the last Update, which returned true) lies in the on-interval: the
  // time since this vehicle's attack switched on (its first attacked sample) and the time
  // until its schedule switches it off (the window's end, the period's duty, the random
  // schedule's next switch, the trigger's duration; +inf with neither window end nor schedule).
  AttackClock Clock(double t) const;
  // The first attacked sample of the current on-interval [s] (NaN before any).
  double onset() const { return onset_; }
  // The instant the current on-interval ends [s].
  double off_at() const { return off_at_; }

 private:
  const SensorAttack* attack_;
  std::mt19937_64 rng_;
  bool on_ = false;
  double next_switch_ = 0.0;
  std::optional<double> triggered_at_;
  bool was_on_ = false;
  double onset_ = std::numeric_limits<double>::quiet_NaN();
  double off_at_ = std::numeric_limits<double>::infinity();
  bool Track(bool on, double t);
};

}  // namespace accattack
