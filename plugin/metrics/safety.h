#pragma once

#include <cmath>
#include <string>

#include "model/observation.h"
#include "model/validate.h"

namespace accattack {

// Surrogate safety measures of car following (docs/metrics.md#safety-measures), the same
// definitions as SUMO's SSM device (MSDevice_SSM, lead/follow encounters): the gap is the
// bumper-to-bumper spacing s (leader's back - follower's front), the closing speed is -dv
// (seed eq. 2.3: dv = v_leader - v), both at the same instant, no extrapolation.

// Ranges of <safety ttc drac pet range> (docs/experiments.md).
inline constexpr ValueRange kSafetyTtcRange{0.0, 100.0, true, false, "s"};
inline constexpr ValueRange kSafetyDracRange{0.0, 20.0, true, false, "m/s^2"};
inline constexpr ValueRange kSafetyPetRange{0.0, 100.0, true, false, "s"};
inline constexpr ValueRange kSafetyRangeRange{0.0, 10000.0, true, false, "m"};

// <safety ttc drac pet range/>: the thresholds that make an encounter a conflict, and the range
// within which a leader is considered. Defaults: SUMO's SSM device (its documentation and
// MSDevice_SSM.cpp's DEFAULT_THRESHOLD_* and DEFAULT_RANGE).
struct SafetyThresholds {
  double ttc_s = 3.0;      // TTC below this is a conflict; TET/TIT count time below it [s]
  double drac_mps2 = 3.0;  // DRAC above this is a conflict [m/s^2]
  double pet_s = 2.0;      // PET below this is a conflict (SUMO: crossing/merging only) [s]
  double range_m = 50.0;   // a leader farther than this is not considered [m]
  std::string where;       // file:line of the element ("" when built in code)
  // Throws InvalidInput naming the field, value and range.
  void Validate() const;
};

// Time to collision [s]: s / (-dv) while closing (dv < 0) on a leader within range_m; 0 when
// s <= 0 (the collision has happened, as SUMO's computeTTC); NaN otherwise (no leader, out of
// range, not closing).
double TimeToCollision(const Observation& o, double range_m);
// Deceleration rate to avoid a crash [m/s^2]: dv^2 / (2 s) while closing on a leader within
// range_m; 0 when not closing; NaN with no leader in range or s <= 0 (SUMO: undefined).
double DecelerationToAvoidCrash(const Observation& o, double range_m);

// One vehicle's running safety measures over its samples (in time order). Time exposed (TET)
// and the time-integrated TTC (TIT, Minderhoud & Bovy 2001) count each sample after the first
// over the time since the previous sample: TET = sum dt [TTC < ttc*], TIT = sum dt (ttc* - TTC)
// over the same samples.
struct SafetyTally {
  double min_ttc_s = NAN;            // NaN: never closing in range
  double min_ttc_time_s = NAN;
  double min_perceived_ttc_s = NAN;  // from what the vehicle perceived (after the attack)
  double min_perceived_ttc_time_s = NAN;
  double max_drac_mps2 = NAN;        // NaN: never a leader in range
  double max_drac_time_s = NAN;
  double tet_s = 0.0;
  double tit_s2 = 0.0;
  double perceived_tet_s = 0.0;
  long samples_below_ttc = 0;
  long samples = 0;
  double last_t = NAN;

  // The sample at time t: the true observation, what was perceived (null: none).
  void Add(double t, const Observation& truth, const Observation* perceived,
           const SafetyThresholds& th);
};

}  // namespace accattack
