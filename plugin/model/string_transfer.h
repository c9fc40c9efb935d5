#pragma once

#include <string>
#include <vector>

#include "model/partials.h"

namespace accattack {

// A follower of a homogeneous platoon linearised at its equilibrium, as the gains of
//   u = k_s s + k_v v + k_p v_p + k_pa a_p + k_a a  (+ platoon-leader terms)
// (s its spacing, v its speed, a its realised acceleration, v_p and a_p its predecessor's speed
// and realised acceleration, from the radar or the beacon). Terms in the platoon leader's
// speed or acceleration are the same for every follower of one platoon and cancel in the
// spacing errors' propagation (Rajamani 2012, section 7.6), so they are not needed here.
struct FollowerGains {
  double k_s = 0.0;   // [1/s^2]
  double k_v = 0.0;   // [1/s]
  double k_p = 0.0;   // [1/s]
  double k_pa = 0.0;  // [-]
  double k_a = 0.0;   // [-]
};

// From a law's partials (f_dv multiplies v_p - v; f_vl the beacon's v_p; f_al its a_p).
inline FollowerGains GainsOf(const CfPartials& d) {
  return {d.f_s, d.f_v - d.f_dv, d.f_dv + d.f_vl, d.f_al, 0.0};
}

// The transfer from the predecessor's spacing error to the follower's, S_i(p) / S_{i-1}(p)
// (equal to V_i / V_{i-1} in a homogeneous string), as polynomials in p with the highest power
// first; `model` says where it comes from (check's report), "partials" for a memoryless law
// without acceleration terms and without an engine lag (seed eq. 2.1-2.3's G).
struct FollowerTransfer {
  std::vector<double> num, den;
  std::string model;
  std::string note;  // a law's closed-form condition, if any (docs/check.md)
};

// With the first-order engine lag tau [s] in the plant (tau a' = -a + u, actuatorLag):
//   H(p) = (k_pa p^2 + k_p p + k_s) / (tau p^3 + (1 - k_a) p^2 - k_v p + k_s).
inline FollowerTransfer LaggedFollowerTransfer(const FollowerGains& k, double lag_s,
                                               std::string model) {
  FollowerTransfer t;
  t.num = {k.k_pa, k.k_p, k.k_s};
  t.den = {lag_s, 1.0 - k.k_a, -k.k_v, k.k_s};
  t.model = std::move(model);
  return t;
}

}  // namespace accattack
