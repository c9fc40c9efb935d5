#include "util/seeded_hash.h"

#include <cmath>
#include <numbers>

namespace accattack {

namespace {
std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
// (0, 1]: never 0, so the logarithm of Box-Muller is finite.
double UnitOpenClosed(std::uint64_t z) { return (static_cast<double>(z >> 11) + 1.0) * 0x1.0p-53; }
}  // namespace

std::uint64_t NoiseKey(std::uint64_t seed, std::string_view vehicle) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the id
  for (unsigned char c : vehicle) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return SplitMix64(h ^ SplitMix64(seed));
}

double StandardNormal(std::uint64_t key, long k, unsigned channel) {
  const std::uint64_t base =
      SplitMix64(key ^ SplitMix64(static_cast<std::uint64_t>(k) * 0x2545f4914f6cdd1dull + channel));
  const double u1 = UnitOpenClosed(SplitMix64(base));
  const double u2 = UnitOpenClosed(SplitMix64(base ^ 0xd1b54a32d192ed03ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double UniformDraw(std::uint64_t key, long k, unsigned channel) {
  const std::uint64_t base =
      SplitMix64(key ^ SplitMix64(static_cast<std::uint64_t>(k) * 0x2545f4914f6cdd1dull + channel));
  return static_cast<double>(SplitMix64(base) >> 11) * 0x1.0p-53;
}

}  // namespace accattack
