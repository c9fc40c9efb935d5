#include "detect/plausibility.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

namespace accattack {

namespace {

constexpr double kEps = 1e-9;  // times are t0 + k dt in floating point

class PlausibilityDetector final : public Detector {
 public:
  explicit PlausibilityDetector(const PlausibilityParams& p) : p_(p) {}

  double Update(const DetectorInput& in) override {
    read_ = in.beacons != nullptr ? &in.beacons->arrived : nullptr;
    failed_.fill(0);
    if (!in.has_leader || in.new_track) {  // a new radar track: a new sender to hear first
      heard_ = false;
      gap_flagged_ = false;
    }
    if (read_ != nullptr) {
      for (const Beacon& b : *read_) Check(b, in.t);
    }
    Gap(in);
    long n = 0;
    for (long f : failed_) n += f;
    return Window(n, in.dt);
  }
  const std::vector<Beacon>* BeaconsRead() const override { return read_; }
  const CheckFailures* FailedChecks() const override { return &failed_; }

 private:
  void Fail(PlausibilityCheck c) { ++failed_[static_cast<size_t>(c)]; }

  // The checks of one beacon, against the previous one (if heard on this track).
  void Check(const Beacon& b, double t) {
    if (t - b.sent_s > p_.max_age_s + kEps) Fail(PlausibilityCheck::kAge);
    const double v = b.leader_speed_mps, a = b.leader_accel_mps2;
    if (v < -p_.speed_tol_mps || v > p_.max_speed_mps + p_.speed_tol_mps) Fail(PlausibilityCheck::kSpeed);
    if (a > p_.max_accel_mps2 || a < -p_.max_decel_mps2) Fail(PlausibilityCheck::kAccel);
    if (prev_ && heard_) {
      const double interval = b.sent_s - prev_->sent_s;
      if (interval < p_.min_interval_s - kEps) Fail(PlausibilityCheck::kFrequency);
      if (interval > kEps && interval <= p_.max_interval_s + kEps) {
        const double a1 = prev_->leader_accel_mps2;
        const double lo = std::min(a1, a) * interval - p_.speed_tol_mps;
        const double hi = std::max(a1, a) * interval + p_.speed_tol_mps;
        const double dv = v - prev_->leader_speed_mps;
        if (dv < lo || dv > hi) Fail(PlausibilityCheck::kSpeedChange);
      }
    }
    prev_ = b;
    heard_ = true;
    gap_flagged_ = false;
    last_arrival_s_ = t;
  }

  // A sender of the current track that falls silent for more than max_interval: one failure per
  // gap, at the step the gap exceeds it.
  void Gap(const DetectorInput& in) {
    if (!heard_ || gap_flagged_ || !in.has_leader) return;
    if (in.t - last_arrival_s_ > p_.max_interval_s + kEps) {
      Fail(PlausibilityCheck::kFrequency);
      gap_flagged_ = true;
    }
  }

  // The failures of the last window's steps.
  double Window(long n, double dt) {
    const size_t steps = static_cast<size_t>(std::max<long>(1, std::lround(p_.window_s / dt)));
    window_.push_back(n);
    count_ += n;
    while (window_.size() > steps) {
      count_ -= window_.front();
      window_.pop_front();
    }
    return static_cast<double>(count_);
  }

  PlausibilityParams p_;
  const std::vector<Beacon>* read_ = nullptr;  // the channel's, valid during the step
  CheckFailures failed_{};
  std::optional<Beacon> prev_;   // the previous beacon heard
  bool heard_ = false;           // the current radar track's sender was heard
  bool gap_flagged_ = false;     // the current silence was counted
  double last_arrival_s_ = 0.0;  // [s]
  std::deque<long> window_;
  long count_ = 0;
};

}  // namespace

const char* ToString(PlausibilityCheck check) {
  switch (check) {
    case PlausibilityCheck::kFrequency: return "frequency";
    case PlausibilityCheck::kAge: return "age";
    case PlausibilityCheck::kSpeed: return "speed";
    case PlausibilityCheck::kAccel: return "accel";
    case PlausibilityCheck::kSpeedChange: return "speedChange";
    case PlausibilityCheck::kCount: break;
  }
  return "?";
}

std::unique_ptr<Detector> MakePlausibilityDetector(const PlausibilityParams& p) {
  return std::make_unique<PlausibilityDetector>(p);
}

}  // namespace accattack
