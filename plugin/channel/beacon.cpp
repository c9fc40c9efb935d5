#include "channel/beacon.h"

#include <algorithm>

#include "util/seeded_hash.h"

namespace accattack {

const std::vector<Beacon>& BeaconLink::Update(long k, double t, double dt, bool sends,
                                              double speed_mps, std::uint64_t key,
                                              double accel_mps2, PlanePoint pos) {
  received_.clear();
  // The sender sends a beacon every 1/rate s (at the first step at or after its time).
  if (sends && t + 1e-9 >= next_send_) {
    const double noise = noise_mps_ > 0.0 ? noise_mps_ * StandardNormal(key, k, 7) : 0.0;
    const bool lost = loss_ > 0.0 && UniformDraw(key, k, 8) < loss_;
    if (!lost) in_flight_.push_back({k, t, speed_mps + noise, accel_mps2, pos});
    const double period = 1.0 / rate_hz_;
    next_send_ = std::max(next_send_ + period, t + period - 0.5 * dt);
  }
  while (!in_flight_.empty() && in_flight_.front().sent_s + latency_s_ <= t + 1e-9) {
    received_.push_back(in_flight_.front());
    in_flight_.pop_front();
  }
  return received_;
}

}  // namespace accattack
