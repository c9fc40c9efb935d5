#include "pipeline/sensor.h"

#include <cmath>
#include <tuple>

#include "model/validate.h"

#include "util/error.h"

namespace accattack {

void SensorNoise::Validate() const {
  // A radar whose noise has a standard deviation of metres is no longer a sensor: 10 m and
  // 10 m/s are at least 25 times the accuracies of 3GPP TR 22.837 (docs/detection.md).
  for (const auto& [name, sigma, range] :
       {std::tuple{"spacing", sigma_s_m, ValueRange{0.0, 10.0, false, false, "m"}},
        std::tuple{"relativeSpeed", sigma_dv_mps, ValueRange{0.0, 10.0, false, false, "m/s"}}}) {
    if (!range.Contains(sigma)) {
      throw InvalidInput(std::string(name) + "=" + FormatNumber(sigma) +
                         ", expected a standard deviation " + range.Text());
    }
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
