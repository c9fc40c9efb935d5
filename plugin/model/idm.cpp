#include "model/idm.h"

#include <algorithm>
#include <cmath>

#include "model/validate.h"

namespace accattack {

void IdmParams::Validate() const {
  RequirePositive("IDM", "v0", v0);
  RequireNonNegative("IDM", "T", T);
  RequireNonNegative("IDM", "s0", s0);
  RequirePositive("IDM", "a", a);
  RequirePositive("IDM", "b", b);
  RequirePositive("IDM", "delta", delta);
}

double IdmAccel(const Observation& obs, const IdmParams& p) {
  const double free_term = 1.0 - std::pow(obs.v / p.v0, p.delta);
  if (!obs.has_leader) return p.a * free_term;
  // seed eq. 3.5; dv is leader minus own speed, so approaching means dv < 0.
  const double s_star =
      p.s0 + std::max(0.0, obs.v * p.T - obs.v * obs.dv / (2.0 * std::sqrt(p.a * p.b)));
  const double ratio = s_star / obs.s;
  return p.a * (free_term - ratio * ratio);
}

double IdmEquilibriumSpacing(double v, const IdmParams& p) {
  RequireInRange("IDM equilibrium", "v", v, 0.0, p.v0, /*upper_open=*/true);
  return (p.s0 + v * p.T) / std::sqrt(1.0 - std::pow(v / p.v0, p.delta));
}

}  // namespace accattack
