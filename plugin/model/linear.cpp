#include "model/linear.h"

#include "model/validate.h"

namespace accattack {

void LinearParams::Validate() const {
  RequirePositive("linear", "ks", k_s);
  RequirePositive("linear", "kv", k_v);
  RequireNonNegative("linear", "s0", s0);
  RequirePositive("linear", "h", h);
  RequirePositive("linear", "cruiseSpeed", cruise_speed);
  RequirePositive("linear", "cruiseGain", cruise_gain);
}

double LinearAccel(const Observation& obs, const LinearParams& p) {
  if (!obs.has_leader) return p.cruise_gain * (p.cruise_speed - obs.v);
  return p.k_s * (obs.s - p.s0 - p.h * obs.v) + p.k_v * obs.dv;
}

CfPartials LinearPartials(const Observation& obs, const LinearParams& p) {
  CfPartials d;
  if (!obs.has_leader) {
    d.f_v = -p.cruise_gain;
    return d;
  }
  d.f_s = p.k_s;
  d.f_dv = p.k_v;
  d.f_v = -p.k_s * p.h;
  return d;
}

double LinearEquilibriumSpacing(double v, const LinearParams& p) { return p.s0 + p.h * v; }

}  // namespace accattack
