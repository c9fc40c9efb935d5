#include "detect/detector.h"

#include <Eigen/Dense>
#include <cmath>
#include <deque>
#include <vector>

#include "analysis/measured_stealth.h"
#include "detect/plausibility.h"
#include "attack/sensor_attack.h"
#include "model/validate.h"
#include "util/seeded_hash.h"
#include "util/error.h"

namespace accattack {

namespace {

// Steps in a window of `window_s` at step dt (at least one).
long WindowSteps(double window_s, double dt) {
  return std::max<long>(1, std::lround(window_s / dt));
}

// Two-sided CUSUM on a standardised residual z: S+ = max(0, S+ + z - k), S- = max(0, S- - z - k).
struct Cusum {
  double drift = 0.5;
  double up = 0.0, down = 0.0;
  double Add(double z) {
    up = std::max(0.0, up + z - drift);
    down = std::max(0.0, down - z - drift);
    return Value();
  }
  double Value() const { return std::max(up, down); }
};

class ConsistencyDetector final : public Detector {
 public:
  explicit ConsistencyDetector(const ConsistencyParams& p) : p_(p) { cusum_.drift = p.drift; }
  double Update(const DetectorInput& in) override {
    if (!in.has_leader || in.new_track || n_ < 0) {
      StartBlock(in);
      if (!in.has_leader) n_ = -1;  // no spacing to compare: wait for a leader
      return cusum_.Value();
    }
    integral_ += 0.5 * (dv_prev_ + in.dv) * in.dt;
    dv_prev_ = in.dv;
    ++n_;
    if (n_ >= WindowSteps(p_.window_s, in.dt)) {
      const double T = static_cast<double>(n_) * in.dt;
      const double r = (in.s - s0_) / T - integral_ / T;
      cusum_.Add(r / p_.sigma_mps);
      StartBlock(in);
    }
    return cusum_.Value();
  }

 private:
  void StartBlock(const DetectorInput& in) {
    s0_ = in.s;
    dv_prev_ = in.dv;
    integral_ = 0.0;
    n_ = 0;
  }
  ConsistencyParams p_;
  Cusum cusum_;
  long n_ = -1;  // steps in the current block; -1: not started
  double s0_ = 0.0, dv_prev_ = 0.0, integral_ = 0.0;
};

class KalmanDetector final : public Detector {
 public:
  explicit KalmanDetector(const KalmanParams& p) : p_(p) {
    R_ << p.sigma_s_m * p.sigma_s_m, 0.0, 0.0, p.sigma_dv_mps * p.sigma_dv_mps;
  }
  double Update(const DetectorInput& in) override {
    const Eigen::Vector2d z(in.s, in.v + in.dv);  // spacing, leader speed
    if (!in.has_leader) {
      started_ = false;
      return Statistic();
    }
    if (!started_ || in.new_track) {
      x_ = z;
      P_ = R_;
      started_ = true;
      return Statistic();
    }
    // Euler kinematics as SUMO moves vehicles: s_k = s_{k-1} + (vL_k - v_k) dt, vL_k =
    // vL_{k-1} + a dt with the leader's acceleration a white noise.
    const double dt = in.dt;
    Eigen::Matrix2d F;
    F << 1.0, dt, 0.0, 1.0;
    const Eigen::Vector2d G(dt * dt, dt);
    const double q = p_.accel_noise_mps2 * p_.accel_noise_mps2;
    x_ = F * x_ + Eigen::Vector2d(-in.v * dt, 0.0);
    P_ = F * P_ * F.transpose() + q * G * G.transpose();
    const Eigen::Vector2d nu = z - x_;
    const Eigen::Matrix2d S = P_ + R_;
    const Eigen::Matrix2d S_inv = S.inverse();
    const double nis = nu.dot(S_inv * nu);
    const Eigen::Matrix2d K = P_ * S_inv;
    x_ += K * nu;
    // Joseph form: stays symmetric positive definite.
    const Eigen::Matrix2d I_K = Eigen::Matrix2d::Identity() - K;
    P_ = I_K * P_ * I_K.transpose() + K * R_ * K.transpose();
    const size_t n = static_cast<size_t>(WindowSteps(p_.window_s, dt));
    window_.push_back(nis);
    sum_ += nis;
    while (window_.size() > n) {
      sum_ -= window_.front();
      window_.pop_front();
    }
    if (++adds_ % 4096 == 0) {  // re-sum now and then: no drift of the running sum
      sum_ = 0.0;
      for (double v : window_) sum_ += v;
    }
    return Statistic();
  }

 private:
  double Statistic() const { return std::max(0.0, sum_); }
  KalmanParams p_;
  Eigen::Matrix2d R_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  bool started_ = false;
  std::deque<double> window_;
  double sum_ = 0.0;
  long adds_ = 0;
};

class RdcDetector final : public Detector {
 public:
  explicit RdcDetector(const RdcParams& p) : p_(p) {}
  double Update(const DetectorInput& in) override {
    bool violated = false;
    if (in.attack_active && in.attack != nullptr && in.law != nullptr && in.truth.has_leader) {
      violated = !SampleMeetsStealthConditions(*in.attack, *in.law, in.truth, {}, in.clock);
    }
    const size_t n = static_cast<size_t>(WindowSteps(p_.window_s, in.dt));
    window_.push_back(violated ? 1 : 0);
    count_ += violated ? 1 : 0;
    while (window_.size() > n) {
      count_ -= window_.front();
      window_.pop_front();
    }
    return static_cast<double>(count_) / static_cast<double>(n);
  }

 private:
  RdcParams p_;
  std::deque<char> window_;
  long count_ = 0;
};

class CrosscheckDetector final : public Detector {
 public:
  explicit CrosscheckDetector(const CrosscheckParams& p) : p_(p) { cusum_.drift = p.drift; }
  double Update(const DetectorInput& in) override {
    read_ = in.beacons != nullptr ? &in.beacons->arrived : nullptr;
    // Own estimate of the leader's speed, kept for as long as a beacon can be late.
    const double latency = in.beacons != nullptr ? in.beacons->latency_s : p_.Latency();
    const double horizon = latency + 2.0 * in.dt;
    estimates_.push_back({in.t, in.has_leader, in.v + in.dv});
    while (!estimates_.empty() && estimates_.front().t < in.t - horizon - 1e-9) estimates_.pop_front();
    if (read_ == nullptr) return cusum_.Value();
    for (const Beacon& beacon : *read_) {
      for (const Sample& e : estimates_) {
        if (std::abs(e.t - beacon.sent_s) < 0.5 * in.dt) {
          if (e.valid) cusum_.Add((e.value - beacon.leader_speed_mps) / p_.sigma_mps);
          break;
        }
      }
    }
    return cusum_.Value();
  }
  const std::vector<Beacon>* BeaconsRead() const override { return read_; }

 private:
  struct Sample {
    double t;
    bool valid;
    double value;
  };
  CrosscheckParams p_;
  Cusum cusum_;
  std::deque<Sample> estimates_;
  const std::vector<Beacon>* read_ = nullptr;  // the channel's, valid during the step
};

void RequireParamIn(const DetectorSpec& d, const char* name, double x, const ValueRange& range) {
  if (!range.Contains(x)) {
    throw InvalidInput(d.where + ": detector '" + d.id + "' " + name + "=" + FormatNumber(x) +
                       ", expected a finite number " + range.Text());
  }
}

void ValidateLink(const DetectorSpec& d, const ObserverLinkParams& l) {
  RequireParamIn(d, "rate", l.Rate(), {0.0, 100.0, true, false, "Hz"});
  RequireParamIn(d, "latency", l.Latency(), {0.0, 10.0, false, false, "s"});
  RequireParamIn(d, "beaconNoise", l.BeaconNoise(), {0.0, 100.0, false, false, "m/s"});
}

// plausibility's thresholds (docs/detection.md, "Beacon plausibility").
void ValidatePlausibility(const DetectorSpec& d, const PlausibilityParams& p) {
  RequireParamIn(d, "window", p.window_s, {0.0, 3600.0, true, false, "s"});
  RequireParamIn(d, "minInterval", p.min_interval_s, {0.0, 10.0, false, false, "s"});
  RequireParamIn(d, "maxInterval", p.max_interval_s, {0.0, 60.0, true, false, "s"});
  RequireParamIn(d, "maxAge", p.max_age_s, {0.0, 60.0, true, false, "s"});
  RequireParamIn(d, "maxSpeed", p.max_speed_mps, kPositiveSpeedRange);
  RequireParamIn(d, "maxAccel", p.max_accel_mps2, kAccelRange);
  RequireParamIn(d, "maxDecel", p.max_decel_mps2, kAccelRange);
  RequireParamIn(d, "speedTolerance", p.speed_tol_mps, {0.0, 100.0, false, false, "m/s"});
  RequireParamIn(d, "positionTolerance", p.position_tol_m, {0.0, 1000.0, false, false, "m"});
  RequireParamIn(d, "rangeTolerance", p.range_tol_m, {0.0, 1000.0, false, false, "m"});
  RequireParamIn(d, "length", p.length_m, {0.0, 100.0, false, false, "m"});
  RequireParamIn(d, "appearanceRange", p.appearance_range_m, {0.0, 10000.0, false, false, "m"});
  if (!(p.min_interval_s < p.max_interval_s)) {
    throw InvalidInput(d.where + ": detector '" + d.id + "' minInterval=" +
                       FormatNumber(p.min_interval_s) + " s is not below maxInterval=" +
                       FormatNumber(p.max_interval_s) + " s");
  }
}

// A link whose honest beacons fail plausibility's timing checks at every beacon: refused.
// `what` names the link's rate and latency (an observer link's attributes, or a law's).
void RequireHonestLinkPasses(const DetectorSpec& d, double rate_hz, double latency_s,
                             const std::string& what) {
  const PlausibilityParams& p = d.plausibility;
  const double period = 1.0 / rate_hz;
  std::string why;
  if (period > p.max_interval_s + 1e-9) {
    why = "its beacons come every " + FormatNumber(period) + " s, more than maxInterval=" +
          FormatNumber(p.max_interval_s) + " s";
  } else if (period < p.min_interval_s - 1e-9) {
    why = "its beacons come every " + FormatNumber(period) + " s, less than minInterval=" +
          FormatNumber(p.min_interval_s) + " s";
  } else if (latency_s > p.max_age_s + 1e-9) {
    why = "its latency " + FormatNumber(latency_s) + " s is more than maxAge=" +
          FormatNumber(p.max_age_s) + " s";
  }
  if (why.empty()) return;
  throw InvalidInput(d.where + ": detector '" + d.id + "' reads " + what + ": " + why +
                     ", so every honest beacon would fail a check");
}

// The detectors' parameter ranges (docs/detection.md).
constexpr ValueRange kWindowRange{0.0, 3600.0, true, false, "s"};
constexpr ValueRange kSigmaRange{0.0, 100.0, true, false, "m/s"};
constexpr ValueRange kDriftRange{0.0, 100.0, false, false, "sigma"};
// A CUSUM or NIS-sum statistic is >= 0; 1e9 is beyond any statistic of a run of 1e9 steps
// with a window of 3600 s.
constexpr ValueRange kThresholdRange{0.0, 1e9, false, false, ""};

}  // namespace

const char* ToString(DetectorType type) {
  switch (type) {
    case DetectorType::kConsistency:
      return "consistency";
    case DetectorType::kKalman:
      return "kalman";
    case DetectorType::kRdc:
      return "rdc";
    case DetectorType::kCrosscheck:
      return "crosscheck";
    case DetectorType::kPlausibility:
      return "plausibility";
  }
  return "?";
}

DetectorType ParseDetectorType(const std::string& name) {
  if (name == "consistency") return DetectorType::kConsistency;
  if (name == "kalman") return DetectorType::kKalman;
  if (name == "rdc") return DetectorType::kRdc;
  if (name == "crosscheck") return DetectorType::kCrosscheck;
  if (name == "plausibility") return DetectorType::kPlausibility;
  throw InvalidInput("type=\"" + name +
                     "\", expected consistency, kalman, rdc, crosscheck or plausibility");
}

void DetectorSpec::Validate() const {
  if (!std::isfinite(threshold)) {
    throw InvalidInput(where + ": detector '" + id + "' threshold=" + FormatNumber(threshold) +
                       ", expected a finite number");
  }
  if (type != DetectorType::kRdc) RequireParamIn(*this, "threshold", threshold, kThresholdRange);
  switch (type) {
    case DetectorType::kConsistency:
      RequireParamIn(*this, "window", consistency.window_s, kWindowRange);
      RequireParamIn(*this, "sigma", consistency.sigma_mps, kSigmaRange);
      RequireParamIn(*this, "drift", consistency.drift, kDriftRange);
      break;
    case DetectorType::kKalman:
      RequireParamIn(*this, "sigmaSpacing", kalman.sigma_s_m, {0.0, 100.0, true, false, "m"});
      RequireParamIn(*this, "sigmaRelativeSpeed", kalman.sigma_dv_mps, kSigmaRange);
      RequireParamIn(*this, "accelNoise", kalman.accel_noise_mps2, kAccelRange);
      RequireParamIn(*this, "window", kalman.window_s, kWindowRange);
      break;
    case DetectorType::kRdc:
      RequireParamIn(*this, "window", rdc.window_s, kWindowRange);
      if (!(threshold >= 0.0 && threshold < 1.0)) {
        throw InvalidInput(where + ": detector '" + id + "' threshold=" + FormatNumber(threshold) +
                           ", expected a fraction of the window's steps in [0, 1)");
      }
      break;
    case DetectorType::kCrosscheck:
      ValidateLink(*this, crosscheck);
      RequireParamIn(*this, "sigma", crosscheck.sigma_mps, kSigmaRange);
      RequireParamIn(*this, "drift", crosscheck.drift, kDriftRange);
      break;
    case DetectorType::kPlausibility:
      ValidateLink(*this, plausibility);
      ValidatePlausibility(*this, plausibility);
      break;
  }
}

const ObserverLinkParams* DetectorSpec::BeaconLink() const {
  if (type == DetectorType::kCrosscheck) return &crosscheck;
  if (type == DetectorType::kPlausibility) return &plausibility;
  return nullptr;
}

LinkSpec ObserverLinkParams::ObserverLink(std::uint64_t key) const {
  LinkSpec l;
  l.kind = LinkSpec::Kind::kObserver;
  l.rate_hz = Rate();
  l.latency_s = Latency();
  l.noise_mps = BeaconNoise();
  l.key = key;
  return l;
}

void DetectorSpec::CheckObserverLink() const {
  if (type != DetectorType::kPlausibility) return;
  RequireHonestLinkPasses(*this, plausibility.Rate(), plausibility.Latency(),
                          "an observer link (rate " + FormatNumber(plausibility.Rate()) +
                              " Hz, latency " + FormatNumber(plausibility.Latency()) +
                              " s) on a vehicle whose law reads no beacons");
}

void DetectorSpec::CheckAgainstLawLink(const std::string& controller,
                                       const std::string& controller_where,
                                       const V2vLinkParams& law) const {
  const ObserverLinkParams* link = BeaconLink();
  if (link == nullptr) return;
  const auto differs = [&](const char* name, const std::optional<double>& own, double law_value,
                           const char* law_name) {
    if (!own || *own == law_value) return;
    throw InvalidInput(where + ": detector '" + id + "' " + name + "=" + FormatNumber(*own) +
                       " differs from controller '" + controller + "' (" + controller_where +
                       ") " + law_name + "=" + FormatNumber(law_value) +
                       ": on a vehicle whose law receives beacons the " + ToString(type) +
                       " detector reads that law's beacons; leave " + name +
                       " out or give the law's value");
  };
  differs("rate", link->rate_hz, law.rate_hz, "beaconRate");
  differs("latency", link->latency_s, law.latency_s, "beaconLatency");
  differs("beaconNoise", link->beacon_noise_mps, 0.0, "beacon noise");
  if (type == DetectorType::kPlausibility) {
    RequireHonestLinkPasses(*this, law.rate_hz, law.latency_s,
                            "controller '" + controller + "' (" + controller_where +
                                ") law's link (beaconRate " + FormatNumber(law.rate_hz) +
                                ", beaconLatency " + FormatNumber(law.latency_s) + ")");
  }
}

std::unique_ptr<Detector> DetectorSpec::Make() const {
  switch (type) {
    case DetectorType::kConsistency:
      return std::make_unique<ConsistencyDetector>(consistency);
    case DetectorType::kKalman:
      return std::make_unique<KalmanDetector>(kalman);
    case DetectorType::kRdc:
      return std::make_unique<RdcDetector>(rdc);
    case DetectorType::kCrosscheck:
      return std::make_unique<CrosscheckDetector>(crosscheck);
    case DetectorType::kPlausibility:
      return MakePlausibilityDetector(plausibility);
  }
  return nullptr;
}

double Chi2SurvivalEven(double x, int dof) {
  if (dof <= 0 || dof % 2 != 0) throw InvalidInput("chi-square: degrees of freedom must be even and > 0");
  if (!(x > 0.0)) return 1.0;
  const double h = 0.5 * x;
  double sum = 0.0;
  if (h < 700.0) {  // exp(-h) sum_{i < dof/2} h^i / i!
    double term = std::exp(-h);
    sum = term;
    for (int i = 1; i < dof / 2; ++i) {
      term *= h / static_cast<double>(i);
      sum += term;
    }
  } else {  // exp(-h) underflows: the same sum in logs
    double log_sum = -INFINITY;
    for (int i = 0; i < dof / 2; ++i) {
      const double lt = -h + i * std::log(h) - std::lgamma(i + 1.0);
      log_sum = std::max(log_sum, lt) + std::log1p(std::exp(-std::abs(log_sum - lt)));
    }
    sum = std::exp(log_sum);
  }
  return std::min(1.0, sum);
}

double Chi2QuantileEven(double p, int dof) {
  if (!(p > 0.0 && p < 1.0)) throw InvalidInput("chi-square quantile: probability must be in (0, 1)");
  double lo = 0.0, hi = std::max(1.0, 2.0 * dof);
  while (Chi2SurvivalEven(hi, dof) > p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Chi2SurvivalEven(mid, dof) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace accattack
