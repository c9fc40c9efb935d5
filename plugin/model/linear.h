#pragma once

#include "model/observation.h"
#include "model/partials.h"

namespace accattack {

// The linear constant-time-gap law a = k_s (s - s0 - h v) + k_v dv: the form Gunter et al.
// identified for seven commercial ACC systems ("Are commercially implemented adaptive cruise
// control systems string stable?", IEEE T-ITS 22(10), 2021, doi 10.1109/TITS.2020.3000682).
// It is OVRV (seed eq. 3.6) with the time-gap names; the defaults are seed Table 2's, which
// come from Gunter et al.'s calibration of a commercial ACC (Gunter et al. 2019).
struct LinearParams {
  double k_s = 0.02;   // gain on the spacing error [1/s^2], > 0
  double k_v = 0.13;   // gain on the relative speed [1/s], > 0
  double s0 = 21.51;   // standstill spacing [m], >= 0
  double h = 1.71;     // constant time gap [s], > 0
  // Speed held when no leader is within sensor range [m/s], > 0.
  double cruise_speed = 30.0;
  // Gain of the speed-control mode used without a leader [1/s], > 0.
  double cruise_gain = 0.4;

  // Throws InvalidInput naming the field, value and violated constraint.
  void Validate() const;
};

// a = k_s (s - s0 - h v) + k_v dv; without a leader a = cruise_gain (cruise_speed - v).
double LinearAccel(const Observation& obs, const LinearParams& p);

// (k_s, k_v, -k_s h) with a leader; (0, 0, -cruise_gain) without.
CfPartials LinearPartials(const Observation& obs, const LinearParams& p);

// s0 + h v [m].
double LinearEquilibriumSpacing(double v, const LinearParams& p);

}  // namespace accattack
