#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace accattack {

// Counter-based pseudo-random numbers: a draw is a pure function of (key, step, channel), so
// a vehicle's noise is the same whatever the engine, the transport, the order in which vehicles
// are visited or the platform (std::normal_distribution is implementation-defined; this is
// splitmix64 + Box-Muller, written out so the numbers are reproducible everywhere).
std::uint64_t NoiseKey(std::uint64_t seed, std::string_view vehicle);
// A standard normal number N(0, 1) for (key, step k, channel).
double StandardNormal(std::uint64_t key, long k, unsigned channel);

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

}  // namespace accattack
