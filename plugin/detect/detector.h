#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attack/profile.h"
#include "channel/v2v_channel.h"
#include "model/observation.h"

namespace accattack {

class CarFollowingLaw;
class SensorAttack;
class V2vChannel;

// What an ACC vehicle's detectors see at one step: its own stream (perceived spacing and
// relative speed, and its own speed, which no attack touches), plus what two of them get from
// outside the radar (documented with each). They observe after the attack stage and before the
// decision stage (pipeline/vehicle_pipeline.h), so an alarm can act at the step it is raised.
struct DetectorInput {
  long k = 0;          // step index
  double t = 0.0;      // [s]
  double dt = 0.0;     // step [s], > 0
  bool has_leader = false;  // a leader is in sensor range
  bool new_track = false;   // the leader changed since the last step (a radar's new track)
  double s = 0.0;      // perceived spacing [m]
  double dv = 0.0;     // perceived relative speed, leader minus own [m/s]
  double v = 0.0;      // own speed [m/s] (trusted: odometry)
  // crosscheck: the beacons the vehicle received at this step on the V2V channel's link the
  // detector reads (channel/v2v_channel.h: its law's link, after the V2V value attack, or the
  // detector's observer link); null: none. DetectionMonitor sets it per detector.
  const ReceivedBeacons* beacons = nullptr;
  // rdc (a white-box reference, not a field detector): the true observation, the attack and
  // whether it is on, and the vehicle's car-following law.
  Observation truth;
  const SensorAttack* attack = nullptr;
  bool attack_active = false;
  AttackClock clock;  // where the active attack is in its time profile
  const CarFollowingLaw* law = nullptr;
};

// One detector on one vehicle. Update returns the test statistic after the sample; the
// detector alarms while statistic > threshold. The statistic never depends on the threshold
// (no reset at an alarm), so one run gives the alarm of every threshold (ROC curves).
// The checks of the plausibility detector (PlausibilityParams), in the order of summary.json's
// "checks"; failures per check at one step.
enum class PlausibilityCheck {
  kFrequency, kAge, kSpeed, kAccel, kSpeedChange, kPosition, kRange, kAppearance, kCount
};
constexpr size_t kPlausibilityChecks = static_cast<size_t>(PlausibilityCheck::kCount);
const char* ToString(PlausibilityCheck check);
using CheckFailures = std::array<long, kPlausibilityChecks>;

class Detector {
 public:
  virtual ~Detector() = default;
  virtual double Update(const DetectorInput& in) = 0;
  // The V2X beacons this detector read at its last Update (DetectorInput::beacons: the
  // channel's), or null for a detector that reads none. The fusion fallback reads them
  // (pipeline/fallback.h), so both read the same beacons.
  virtual const std::vector<Beacon>* BeaconsRead() const { return nullptr; }
  // The plausibility detector's failed checks at its last Update; null for the others.
  virtual const CheckFailures* FailedChecks() const { return nullptr; }
};

enum class DetectorType { kConsistency, kKalman, kRdc, kCrosscheck, kPlausibility };
const char* ToString(DetectorType type);
DetectorType ParseDetectorType(const std::string& name);  // throws InvalidInput

// consistency: a radar measures spacing and relative speed, and d s / d t = dv. Over blocks of
// `window_s` the residual r = (s_end - s_begin) / T - mean(dv) (trapezoid) is normalised by
// `sigma_mps` and fed to a two-sided CUSUM with drift `drift`; statistic max(S+, S-).
struct ConsistencyParams {
  double window_s = 1.0;   // block length [s], in (0, 3600] (at least one step)
  double sigma_mps = 0.2;  // standard deviation of r without attack [m/s], in (0, 100]
  double drift = 0.5;      // CUSUM drift (allowance) in units of sigma, in [0, 100]
};

// kalman: a Kalman filter of the leader (state: spacing and leader speed; the leader's
// acceleration white noise of `accel_noise_mps2`), measured through the perceived spacing and
// own speed + perceived relative speed (noise `sigma_s_m`, `sigma_dv_mps`). Statistic: the
// sum of the normalised innovation squared (NIS) over the last `window_s`, chi-square with
// 2N degrees of freedom (N steps) when the model holds.
struct KalmanParams {
  double sigma_s_m = 0.1;         // [m], in (0, 100]
  double sigma_dv_mps = 0.1;      // [m/s], in (0, 100]
  double accel_noise_mps2 = 1.0;  // [m/s^2], in (0, 20]
  double window_s = 1.0;          // [s], in (0, 3600] (at least one step)
};

// rdc: the rational-driving and collision-avoidance conditions of seed Section 3.3 (eq. 3.12,
// 3.17; multiplicative eq. 3.21-3.23) evaluated at every attacked step on the true
// measurement (the measured-stealth tallies of summary.json's "stealth", sample by sample).
// Statistic: the fraction of the last `window_s` of steps at which the active attack violated
// a condition. A white-box reference: it knows the attack function and the truth, which no
// vehicle does; it shows which alarms the stealth conditions themselves would raise.
struct RdcParams {
  double window_s = 1.0;  // [s], in (0, 3600] (at least one step)
};

// The observer link of a detector that reads beacons (crosscheck, plausibility) on a vehicle
// whose law sends none: every vehicle ahead sends its speed plus Gaussian noise
// `beacon_noise_mps` at `rate_hz`, received `latency_s` later (no loss).
struct ObserverLinkParams {
  // The observer link; given (not nullopt) on a vehicle whose law has a link, they must equal
  // the law's (CheckAgainstLawLink). Rate(), Latency(), BeaconNoise(): with the defaults.
  std::optional<double> rate_hz;           // beacons per second, in (0, 100] (ETSI CAM: 1-10 Hz); 10
  std::optional<double> latency_s;         // [s], in [0, 10]; 0.1
  std::optional<double> beacon_noise_mps;  // [m/s], in [0, 100]; 0.1
  long seed = 0;                           // of the observer link's noise
  double Rate() const { return rate_hz.value_or(10.0); }
  double Latency() const { return latency_s.value_or(0.1); }
  double BeaconNoise() const { return beacon_noise_mps.value_or(0.1); }
  // The observer link of this detector on a vehicle whose law sends none (kObserver, key set
  // by DetectionMonitor).
  LinkSpec ObserverLink(std::uint64_t key) const;
};

// crosscheck: a second source of the leader's speed, the V2X beacons the vehicle receives on
// the V2V channel (channel/v2v_channel.h). Each received beacon (sent at t_b) is compared with
// own speed + perceived relative speed at t_b; the difference normalised by `sigma_mps` feeds
// a two-sided CUSUM. On a vehicle whose law reads beacons (CACC) it reads that law's beacons
// (after a V2V value attack: what the vehicle received); on one whose law reads none it
// declares an observer link in the channel (ObserverLinkParams). The fusion fallback reads
// the same beacons.
struct CrosscheckParams : ObserverLinkParams {
  double sigma_mps = 0.2;          // [m/s], in (0, 100]
  double drift = 0.5;              // in units of sigma, in [0, 100]
};

// plausibility: F2MD's beacon plausibility checks (Kamel et al., F2MD / VeReMi) on the beacons
// the vehicle receives (the same link as a crosscheck: its law's, or an observer link), one
// verdict per check and beacon (docs/detection.md, "Beacon plausibility"):
//   frequency: two beacons sent less than `min_interval_s` apart (or out of order); and, once
//              the current radar track's sender was heard, no beacon for more than
//              `max_interval_s` while the radar has that leader (one failure per gap);
//   age: a beacon older than `max_age_s` on arrival;
//   speed: a beacon speed below -speed_tol_mps or above max_speed_mps + speed_tol_mps;
//   accel: a beacon acceleration above max_accel_mps2 or below -max_decel_mps2;
//   speedChange: the speed change between successive beacons (at most max_interval_s apart)
//                more than speed_tol_mps outside [min(a1, a2), max(a1, a2)] x their interval;
//   position: the distance between successive beacons' positions (at most max_interval_s
//             apart) more than position_tol_m from (v1 + v2) / 2 x their interval;
//   range: the distance from the receiver's front bumper to the beacon's position (both at the
//          send step) more than range_tol_m from the radar's spacing + length_m then (only
//          while the radar had a leader then, and the step is at most max_age_s old);
//   appearance: the first beacon of the current radar track, arriving more than
//               max_interval_s after the track began, claims a position within
//               appearance_range_m (a sender that would have been heard before).
// Statistic: the number of failed checks over the last `window_s` of steps. A link whose honest
// beacons would fail at every beacon (a period beyond [min_interval_s, max_interval_s], a
// latency beyond max_age_s) is refused at load (CheckAgainstLawLink, CheckObserverLink).
struct PlausibilityParams : ObserverLinkParams {
  double window_s = 1.0;          // [s], in (0, 3600] (at least one step)
  double min_interval_s = 0.05;   // [s], in [0, 10]
  double max_interval_s = 1.0;    // [s], in (0, 60]
  double max_age_s = 0.3;         // [s], in (0, 60]
  double max_speed_mps = 70.0;    // [m/s], in (0, 100]
  double max_accel_mps2 = 5.0;    // [m/s^2], in (0, 20]
  double max_decel_mps2 = 10.0;   // [m/s^2], in (0, 20]
  double speed_tol_mps = 1.0;     // [m/s], in [0, 100]
  double position_tol_m = 1.0;    // [m], in [0, 1000]
  double range_tol_m = 2.0;       // [m], in [0, 1000]
  double length_m = 5.0;          // the sender's length [m], in [0, 100]
  double appearance_range_m = 100.0;  // [m], in [0, 10000] (0: never)
};

// <detector id="..." type="..." threshold="..." .../> of an experiment.
struct DetectorSpec {
  std::string id;
  DetectorType type = DetectorType::kConsistency;
  // Alarm while statistic > threshold: in [0, 1e9] (rdc: a fraction in [0, 1)).
  double threshold = 0.0;
  std::string where;       // file:line
  ConsistencyParams consistency;
  KalmanParams kalman;
  RdcParams rdc;
  CrosscheckParams crosscheck;
  PlausibilityParams plausibility;
  // The observer-link parameters of a detector that reads beacons (crosscheck, plausibility);
  // null for the others.
  const ObserverLinkParams* BeaconLink() const;

  // Throws InvalidInput naming the parameter, its value and what was expected.
  void Validate() const;
  // A crosscheck or plausibility detector on a vehicle of controller `controller` (declared
  // at `controller_where`) whose law reads beacons over `law` reads that law's beacons: throws
  // InvalidInput naming both when its rate, latency or beaconNoise is given and differs from
  // the law's link (beaconRate, beaconLatency; the law's link is noise-free). Other detectors:
  // nothing.
  void CheckAgainstLawLink(const std::string& controller, const std::string& controller_where,
                           const V2vLinkParams& law) const;
  // A plausibility detector on a vehicle whose law reads no beacons reads its observer link:
  // throws InvalidInput when that link's honest beacons would fail a check at every beacon.
  // Other detectors: nothing.
  void CheckObserverLink() const;
  std::unique_ptr<Detector> Make() const;
};

// Chi-square survival function P(X > x) for an even number of degrees of freedom (closed
// form: exp(-x/2) sum_{i<dof/2} (x/2)^i / i!).
double Chi2SurvivalEven(double x, int dof);
// The x with Chi2SurvivalEven(x, dof) = p, p in (0, 1) (bisection).
double Chi2QuantileEven(double p, int dof);

}  // namespace accattack
