#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "model/observation.h"
#include "util/seeded_hash.h"

namespace accattack {

// One step's additive sensor noise [m], [m/s].
struct NoiseDraw {
  double ds = 0.0;
  double ddv = 0.0;
};

// <noise spacing="sigma_s" relativeSpeed="sigma_dv" seed="N"/>: white Gaussian noise on the
// true spacing and relative speed a radar reports, before any attack function sees them.
// Own speed (odometry) is not noisy. Independent per vehicle and step (seeded by seed and the
// vehicle id), constant within a step.
struct SensorNoise {
  double sigma_s_m = 0.0;     // standard deviation of the spacing noise [m], in [0, 10]
  double sigma_dv_mps = 0.0;  // standard deviation of the relative-speed noise [m/s], in [0, 10]
  long seed = 0;
  std::string where;  // file:line of <noise>

  bool enabled() const { return sigma_s_m > 0.0 || sigma_dv_mps > 0.0; }
  // Throws InvalidInput for a sigma outside its range (or not finite).
  void Validate() const;
  // The draw of the vehicle with key NoiseKey(seed, id) at step k.
  NoiseDraw Draw(std::uint64_t key, long k) const;
};

// The sensor stage of an ACC vehicle: the radar sees a leader only within `range_m` [m]
// (beyond it, no leader), and its spacing and relative speed carry the step's noise.
// Own speed (odometry) is exact.
struct SensorReading {
  Observation truth;   // after the range: what an ideal radar reports
  Observation sensed;  // truth plus noise: what an attack on the radar falsifies
};
SensorReading Sense(const Observation& measured, double range_m, NoiseDraw noise);

}  // namespace accattack
