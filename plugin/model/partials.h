#pragma once

namespace accattack {

// Closed-form partial derivatives of a car-following law vdot = f(s, dv, v) at one point, in
// the notation of seed eq. 2.6 / 3.8 (beta1 = f_s, beta2 = f_dv, beta3 = f_v). Laws that also
// read V2V inputs report their partials in the leader's speed and acceleration as well.
struct CfPartials {
  double f_s = 0.0;   // d vdot / d s [1/s^2]; rational driving (RDC): > 0
  double f_dv = 0.0;  // d vdot / d dv [1/s]; RDC: > 0
  double f_v = 0.0;   // d vdot / d v [1/s]; RDC: < 0
  double f_vl = 0.0;  // d vdot / d v_l, the V2V leader speed [1/s] (0 for radar-only laws)
  double f_al = 0.0;  // d vdot / d a_l, the V2V leader acceleration [-] (0 for radar-only laws)
};

}  // namespace accattack
