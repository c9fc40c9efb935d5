#include "detect/plausibility.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

namespace accattack {

namespace {

constexpr double kEps = 1e-9;  // times are t0 + k dt in floating point

double Distance(const PlanePoint& a, const PlanePoint& b) { return std::hypot(a.x - b.x, a.y - b.y); }

class PlausibilityDetector final : public Detector {
 public:
  explicit PlausibilityDetector(const PlausibilityParams& p) : p_(p) {}

  double Update(const DetectorInput& in) override {
    read_ = in.beacons != nullptr ? &in.beacons->arrived : nullptr;
    failed_.fill(0);
    if (!in.has_leader || in.new_track || !tracking_) {  // a new radar track: a sender to hear first
      heard_ = false;
      gap_flagged_ = false;
      track_start_s_ = in.t;
      tracking_ = in.has_leader;
    }
    Remember(in);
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
  // What the receiver's own sensors said at one step: for the beacons sent then.
  struct Own {
    double t;
    bool has_leader;
    double s;
    PlanePoint pos;
  };
  void Fail(PlausibilityCheck c) { ++failed_[static_cast<size_t>(c)]; }

  void Remember(const DetectorInput& in) {
    own_.push_back({in.t, in.has_leader, in.s, in.beacons != nullptr ? in.beacons->receiver_pos : PlanePoint{}});
    while (!own_.empty() && own_.front().t < in.t - p_.max_age_s - 2.0 * in.dt - kEps) own_.pop_front();
    dt_ = in.dt;
  }
  const Own* OwnAt(double t) const {
    for (const Own& o : own_) {
      if (std::abs(o.t - t) < 0.5 * dt_) return &o;
    }
    return nullptr;
  }

  // The checks of one beacon, against the previous one (if heard on this track).
  void Check(const Beacon& b, double t) {
    if (t - b.sent_s > p_.max_age_s + kEps) Fail(PlausibilityCheck::kAge);
    const double v = b.leader_speed_mps, a = b.leader_accel_mps2;
    if (v < -p_.speed_tol_mps || v > p_.max_speed_mps + p_.speed_tol_mps) Fail(PlausibilityCheck::kSpeed);
    if (a > p_.max_accel_mps2 || a < -p_.max_decel_mps2) Fail(PlausibilityCheck::kAccel);
    const Own* own = OwnAt(b.sent_s);
    if (own != nullptr && own->has_leader &&
        std::abs(Distance(b.pos, own->pos) - (own->s + p_.length_m)) > p_.range_tol_m) {
      Fail(PlausibilityCheck::kRange);
    }
    if (prev_ && heard_) {
      Successive(*prev_, b);
    } else if (!heard_ && t - track_start_s_ > p_.max_interval_s + kEps && own != nullptr &&
               Distance(b.pos, own->pos) < p_.appearance_range_m) {
      Fail(PlausibilityCheck::kAppearance);
    }
    prev_ = b;
    heard_ = true;
    gap_flagged_ = false;
    last_arrival_s_ = t;
  }

  // Frequency, speed change and position of beacon `b` against the one heard before it.
  void Successive(const Beacon& before, const Beacon& b) {
    const double interval = b.sent_s - before.sent_s;
    if (interval < p_.min_interval_s - kEps) Fail(PlausibilityCheck::kFrequency);
    if (!(interval > kEps && interval <= p_.max_interval_s + kEps)) return;
    const double a1 = before.leader_accel_mps2, a2 = b.leader_accel_mps2;
    const double dv = b.leader_speed_mps - before.leader_speed_mps;
    if (dv < std::min(a1, a2) * interval - p_.speed_tol_mps ||
        dv > std::max(a1, a2) * interval + p_.speed_tol_mps) {
      Fail(PlausibilityCheck::kSpeedChange);
    }
    const double travelled = 0.5 * (before.leader_speed_mps + b.leader_speed_mps) * interval;
    if (std::abs(Distance(b.pos, before.pos) - travelled) > p_.position_tol_m) {
      Fail(PlausibilityCheck::kPosition);
    }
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
  std::deque<Own> own_;          // the last max_age_s of own samples
  double dt_ = 0.0;
  std::optional<Beacon> prev_;   // the previous beacon heard
  bool tracking_ = false;        // the radar has a leader (the current track)
  double track_start_s_ = 0.0;   // [s]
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
    case PlausibilityCheck::kPosition: return "position";
    case PlausibilityCheck::kRange: return "range";
    case PlausibilityCheck::kAppearance: return "appearance";
    case PlausibilityCheck::kCount: break;
  }
  return "?";
}

std::unique_ptr<Detector> MakePlausibilityDetector(const PlausibilityParams& p) {
  return std::make_unique<PlausibilityDetector>(p);
}

}  // namespace accattack
