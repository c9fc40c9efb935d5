#pragma once

#include <cstdint>
#include <string_view>

namespace accattack {

// A uniform number in [0, 1) determined by (seed, id) alone: the same vehicle gets the same
// draw whatever the order of departures, the transport or the platform.
inline double UniformFromId(std::uint64_t seed, std::string_view id) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the id
  for (unsigned char c : id) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);  // splitmix64 finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// Counter-based pseudo-random numbers: a draw is a pure function of (key, step, channel), so
// a vehicle's noise is the same whatever the engine, the transport, the order in which vehicles
// are visited or the platform (std::normal_distribution is implementation-defined; this is
// splitmix64 + Box-Muller, written out so the numbers are reproducible everywhere).
std::uint64_t NoiseKey(std::uint64_t seed, std::string_view vehicle);
// A standard normal number N(0, 1) for (key, step k, channel).
double StandardNormal(std::uint64_t key, long k, unsigned channel);
// A uniform number in [0, 1) for (key, step k, channel) (e.g. whether a beacon is lost).
double UniformDraw(std::uint64_t key, long k, unsigned channel);

}  // namespace accattack
