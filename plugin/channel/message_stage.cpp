#include "channel/message_stage.h"

#include "util/seeded_hash.h"

namespace accattack {

const std::vector<Beacon>& MessageStage::Update(long k, double t, double dt, bool sends,
                                                double speed_mps, std::uint64_t key,
                                                double accel_mps2) {
  const std::vector<Beacon>& radio = radio_->Update(k, t, dt, sends, speed_mps, key, accel_mps2);
  out_.clear();
  switch (attack_.kind) {
    case MessageAttack::Kind::kDelay:
      Delay(radio, t);
      break;
    case MessageAttack::Kind::kJam:
      Jam(radio, key);
      break;
  }
  return out_;
}

void MessageStage::Delay(const std::vector<Beacon>& radio, double t) {
  for (const Beacon& b : radio) held_.push_back({b, t});
  const double delay =
      on_->on ? attack_.delay_s + attack_.delay_rate * on_->since_onset_s : 0.0;
  while (!held_.empty() && t - held_.front().arrived_s + 1e-9 >= delay) {
    out_.push_back(held_.front().beacon);
    held_.pop_front();
  }
}

void MessageStage::Jam(const std::vector<Beacon>& radio, std::uint64_t key) {
  for (const Beacon& b : radio) {
    // Channel 9 of the link's key: independent of the radio's noise (7) and loss (8).
    const bool lost = on_->on && (attack_.loss >= 1.0 || UniformDraw(key, b.sent_k, 9) < attack_.loss);
    if (!lost) out_.push_back(b);
  }
}

}  // namespace accattack
