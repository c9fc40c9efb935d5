#include "channel/message_stage.h"

#include "util/seeded_hash.h"

namespace accattack {

const std::vector<Beacon>& MessageStage::Update(long k, double t, double dt, bool sends,
                                                double speed_mps, std::uint64_t key,
                                                double accel_mps2, PlanePoint pos) {
  const std::vector<Beacon>& radio =
      radio_->Update(k, t, dt, sends, speed_mps, key, accel_mps2, pos);
  out_.clear();
  switch (attack_.kind) {
    case MessageAttack::Kind::kDelay:
      Delay(radio, t);
      break;
    case MessageAttack::Kind::kJam:
      Jam(radio, key);
      break;
    case MessageAttack::Kind::kFreeze:
      Freeze(radio);
      break;
    case MessageAttack::Kind::kReplay:
      Replay(radio);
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

Beacon MessageStage::Resent(const Beacon& b, const Beacon& source) {
  Beacon out = b;
  out.leader_speed_mps = source.leader_speed_mps;
  out.leader_accel_mps2 = source.leader_accel_mps2;
  out.pos = source.pos;
  return out;
}

void MessageStage::Freeze(const std::vector<Beacon>& radio) {
  if (!on_->on) {
    frozen_.reset();
    if (!radio.empty()) last_ = radio.back();
    out_ = radio;
    return;
  }
  for (const Beacon& b : radio) {
    if (!frozen_) frozen_ = last_ ? *last_ : b;
    out_.push_back(Resent(b, *frozen_));
  }
}

void MessageStage::Replay(const std::vector<Beacon>& radio) {
  for (const Beacon& b : radio) history_.push_back(b);
  if (history_.empty()) return;
  // Keep the newest beacon sent at least T before the newest one, and all after it.
  const double newest = history_.back().sent_s;
  while (history_.size() >= 2 && history_[1].sent_s <= newest - attack_.delay_s + 1e-9) {
    history_.pop_front();
  }
  for (const Beacon& b : radio) {
    const Beacon* source = &b;
    if (on_->on) {
      for (const Beacon& h : history_) {
        if (h.sent_s > b.sent_s - attack_.delay_s + 1e-9) break;
        source = &h;
      }
    }
    out_.push_back(Resent(b, *source));
  }
}

}  // namespace accattack
