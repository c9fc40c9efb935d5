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

}  // namespace accattack
