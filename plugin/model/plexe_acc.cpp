#include "model/plexe_acc.h"

#include <algorithm>
#include <string>

#include "model/validate.h"

namespace accattack {

void PlexeCcParams::Validate(const char* what) const {
  RequirePositive(what, "ccDesiredSpeed", desired_speed);
  RequirePositive(what, "kp", kp);
  RequirePositive(what, "ccAccel", cc_accel);
  RequirePositive(what, "ccDecel", cc_decel);
}

double PlexeCcAccel(double v, const PlexeCcParams& p) {
  // SUMO: std::min(myCcAccel, std::max(-myCcDecel, -vars->ccKp * (egoSpeed - desSpeed))).
  return std::min(p.cc_accel, std::max(-p.cc_decel, -p.kp * (v - p.desired_speed)));
}

CfPartials PlexeCcPartials(double v, const PlexeCcParams& p) {
  CfPartials d;
  const double raw = -p.kp * (v - p.desired_speed);
  if (raw < p.cc_accel && raw > -p.cc_decel) d.f_v = -p.kp;
  return d;
}

void PlexeAccParams::Validate() const {
  RequirePositive("PlexeACC", "accHeadwayTime", headway_s);
  RequirePositive("PlexeACC", "lambda", lambda);
  RequireNonNegative("PlexeACC", "standstillGap", standstill_gap);
  RequireNonNegative("PlexeACC", "minGap", min_gap);
  RequirePositive("PlexeACC", "ccGap", cc_gap);
  cc.Validate("PlexeACC");
}

PlexeAccResult PlexeAccStep(const Observation& obs, const PlexeAccParams& p) {
  const double cc = PlexeCcAccel(obs.v, p.cc);
  if (!obs.has_leader) return {cc, PlexeAccMode::kCruise};
  const double gap = obs.s - p.min_gap;
  const double v = obs.v;
  const double vl = obs.v + obs.dv;
  // SUMO: -1.0 / headwayTime * (egoSpeed - predSpeed + accLambda * (-gap2pred +
  // headwayTime * egoSpeed + 2)), in the same order of operations.
  const double acc =
      -1.0 / p.headway_s * (v - vl + p.lambda * (-gap + p.headway_s * v + p.standstill_gap));
  if (gap > p.cc_gap || cc < acc) return {cc, PlexeAccMode::kCruise};
  return {acc, PlexeAccMode::kAcc};
}

CfPartials PlexeAccPartials(const Observation& obs, const PlexeAccParams& p) {
  CfPartials d;
  if (PlexeAccStep(obs, p).mode == PlexeAccMode::kAcc) {
    d.f_s = p.lambda / p.headway_s;
    d.f_dv = 1.0 / p.headway_s;
    d.f_v = -p.lambda;
    return d;
  }
  return PlexeCcPartials(obs.v, p.cc);
}

double PlexeAccEquilibriumSpacing(double v, const PlexeAccParams& p) {
  return p.min_gap + p.standstill_gap + p.headway_s * v;
}

}  // namespace accattack
