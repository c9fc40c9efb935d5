#include "model/ovrv.h"

#include "model/validate.h"

namespace accattack {

void OvrvParams::Validate() const {
  RequirePositive("OVRV", "k1", k1);
  RequirePositive("OVRV", "k2", k2);
  RequireNonNegative("OVRV", "eta", eta);
  RequirePositive("OVRV", "tau", tau);
  RequirePositive("OVRV", "cruiseSpeed", cruise_speed);
  RequirePositive("OVRV", "cruiseGain", cruise_gain);
}

double OvrvAccel(const Observation& obs, const OvrvParams& p) {
  if (!obs.has_leader) return p.cruise_gain * (p.cruise_speed - obs.v);
  return p.k1 * (obs.s - p.eta - p.tau * obs.v) + p.k2 * obs.dv;
}

double OvrvEquilibriumSpacing(double v, const OvrvParams& p) { return p.eta + p.tau * v; }

}  // namespace accattack
