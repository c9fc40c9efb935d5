#include "channel/message_stage.h"

#include <algorithm>
#include <cmath>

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
    case MessageAttack::Kind::kGhost:
      Ghost(radio);
      break;
    default:  // eventualStop and the speed and position falsifications
      Rewrite(radio, key);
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

// While on, with `radio` not empty: the last beacon delivered before the onset, else the first.
const Beacon& MessageStage::Anchor(const std::vector<Beacon>& radio) {
  if (!frozen_) {
    frozen_ = last_ ? *last_ : radio.front();
    const double dx = frozen_->pos.x - on_->receiver_pos.x;
    const double dy = frozen_->pos.y - on_->receiver_pos.y;
    const double d = std::hypot(dx, dy);
    ghost_dir_ = d > 1e-9 ? PlanePoint{dx / d, dy / d} : PlanePoint{1.0, 0.0};
  }
  return *frozen_;
}

bool MessageStage::PassedWhileOff(const std::vector<Beacon>& radio) {
  if (on_->on) return false;
  frozen_.reset();
  if (!radio.empty()) last_ = radio.back();
  out_ = radio;
  return true;
}

void MessageStage::Freeze(const std::vector<Beacon>& radio) {
  if (PassedWhileOff(radio)) return;
  for (const Beacon& b : radio) out_.push_back(Resent(b, Anchor(radio)));
}

void MessageStage::Rewrite(const std::vector<Beacon>& radio, std::uint64_t key) {
  if (PassedWhileOff(radio)) return;
  for (const Beacon& b : radio) {
    if (attack_.kind != MessageAttack::Kind::kEventualStop) {
      out_.push_back(Falsified(b, key));
      continue;
    }
    Beacon stop = b;
    stop.leader_speed_mps = 0.0;
    stop.leader_accel_mps2 = 0.0;
    stop.pos = Anchor(radio).pos;
    out_.push_back(stop);
  }
}

// Channels 10 and 11 of the link's key: independent of the radio's (7, 8) and jam's (9).
Beacon MessageStage::Falsified(const Beacon& b, std::uint64_t key) const {
  using K = MessageAttack::Kind;
  const MessageAttack& m = attack_;
  const auto u = [&](unsigned channel) { return UniformDraw(key, b.sent_k, channel); };
  Beacon out = b;
  double& v = out.leader_speed_mps;
  switch (m.kind) {
    case K::kConstSpeed: v = m.value; break;
    case K::kConstSpeedOffset: v += m.value; break;
    case K::kRandomSpeed: v = m.range * u(10); break;
    case K::kRandomSpeedOffset: v += m.range * (2.0 * u(10) - 1.0); break;
    case K::kConstPos: out.pos = {m.value, m.value_y}; break;
    case K::kConstPosOffset: out.pos = {b.pos.x + m.value, b.pos.y + m.value_y}; break;
    case K::kRandomPos: out.pos = {m.range * u(10), m.range_y * u(11)}; break;
    case K::kRandomPosOffset:
      out.pos = {b.pos.x + m.range * (2.0 * u(10) - 1.0), b.pos.y + m.range_y * (2.0 * u(11) - 1.0)};
      break;
    default: break;
  }
  v = std::max(0.0, v);  // a speed, not a velocity
  return out;
}

void MessageStage::Ghost(const std::vector<Beacon>& radio) {
  if (PassedWhileOff(radio)) return;
  for (const Beacon& b : radio) {
    (void)Anchor(radio);
    if (!attack_.ghost_replace) out_.push_back(b);
    out_.push_back(GhostBeacon(b));
  }
}

Beacon MessageStage::GhostBeacon(const Beacon& b) const {
  const Beacon& a = *frozen_;
  const double tau = std::max(0.0, b.sent_s - a.sent_s);
  const double v0 = a.leader_speed_mps;
  const double d = attack_.ghost_decel;
  // Braking at d until it stands (at v0 / d), then standing.
  const double driving = d > 0.0 ? std::min(tau, v0 / d) : tau;
  const double x = v0 * driving - 0.5 * d * driving * driving;
  Beacon g = b;
  g.leader_speed_mps = v0 - d * driving;
  g.leader_accel_mps2 = d > 0.0 && tau < v0 / d ? -d : 0.0;
  const double along = attack_.ghost_gap_m + x;
  g.pos = {a.pos.x + ghost_dir_.x * along, a.pos.y + ghost_dir_.y * along};
  return g;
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
