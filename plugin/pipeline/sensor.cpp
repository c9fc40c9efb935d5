#include "pipeline/sensor.h"

#include <cmath>

#include "util/error.h"

namespace accattack {

void SensorNoise::Validate() const {
  if (!(std::isfinite(sigma_s_m) && sigma_s_m >= 0.0)) {
    throw InvalidInput("spacing=" + FormatNumber(sigma_s_m) + ", expected a standard deviation >= 0 [m]");
  }
  if (!(std::isfinite(sigma_dv_mps) && sigma_dv_mps >= 0.0)) {
    throw InvalidInput("relativeSpeed=" + FormatNumber(sigma_dv_mps) +
                       ", expected a standard deviation >= 0 [m/s]");
  }
}

NoiseDraw SensorNoise::Draw(std::uint64_t key, long k) const {
  NoiseDraw d;
  if (sigma_s_m > 0.0) d.ds = sigma_s_m * StandardNormal(key, k, 0);
  if (sigma_dv_mps > 0.0) d.ddv = sigma_dv_mps * StandardNormal(key, k, 1);
  return d;
}

SensorReading Sense(const Observation& measured, double range_m, NoiseDraw noise) {
  SensorReading r;
  r.truth = measured;
  if (r.truth.has_leader && r.truth.s > range_m) r.truth.has_leader = false;
  r.sensed = r.truth;
  if (r.sensed.has_leader) {
    r.sensed.s += noise.ds;
    r.sensed.dv += noise.ddv;
  }
  return r;
}

}  // namespace accattack
