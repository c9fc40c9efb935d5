#pragma once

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

 private:
  const SensorAttack* attack_;
  std::mt19937_64 rng_;
  bool on_ = false;
  double next_switch_ = 0.0;
  std::optional<double> triggered_at_;
};

}  // namespace accattack
