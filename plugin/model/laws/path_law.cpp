#include "model/laws/path_law.h"

#include <cmath>

#include "model/laws/plexe_acc_law.h"
#include "model/validate.h"
#include "util/error.h"

namespace accattack {

void PathParams::Validate() const {
  RequireInRange("PATH", "c1", c1, 0.0, 1.0);
  if (!(xi >= 1.0)) {  // SUMO's gains take sqrt(xi^2 - 1): NaN below 1
    throw InvalidInput("PATH: xi = " + FormatNumber(xi) + ", expected >= 1");
  }
  RequirePositive("PATH", "omegaN", omega_n);
  RequireNonNegative("PATH", "constSpacing", spacing);
  acc.Validate();
}

PathGains PathGainsOf(const PathParams& p) {
  // MSCFModel_CC::createVehicleVariables, in its order of operations.
  const double root = std::sqrt(p.xi * p.xi - 1);
  PathGains g{};
  g.a1 = 1 - p.c1;
  g.a2 = p.c1;
  g.a3 = -(2 * p.xi - p.c1 * (p.xi + root)) * p.omega_n;
  g.a4 = -(p.xi + root) * p.omega_n * p.c1;
  g.a5 = -p.omega_n * p.omega_n;
  return g;
}

double PathAccel(const Observation& obs, const V2vInput& pred, const V2vInput& leader,
                 const PathParams& p) {
  if (!obs.has_leader) return PlexeCcAccel(obs.v, p.acc.cc);
  if (!pred.received || !leader.received) return PlexeAccStep(obs, p.acc).accel;
  const PathGains g = PathGainsOf(p);
  const double gap = obs.s - p.acc.min_gap;
  // MSCFModel_CC::_cacc: epsilon = -gap2pred + spacing, epsilon_dot = egoSpeed - predSpeed.
  const double epsilon = -gap + p.spacing;
  const double epsilon_dot = obs.v - pred.leader_speed;
  return g.a1 * pred.leader_accel + g.a2 * leader.leader_accel + g.a3 * epsilon_dot +
         g.a4 * (obs.v - leader.leader_speed) + g.a5 * epsilon;
}

double PathLaw::Accel(const Observation& obs) const {
  const V2vInput agreeing{obs.has_leader, obs.v + obs.dv, 0.0};
  return PathAccel(obs, agreeing, agreeing, p_);
}

// With v_p = v_L = v + dv: f_s = -a5, f_dv = -(a3 + a4), f_v = 0 (constant spacing).
RdcPartials PathLaw::Linearise(const Observation& obs) const {
  return AgreeingBeaconPartials(LineariseCooperative(obs, obs.v + obs.dv));
}

// The predecessor's beacon speed vl apart (f_vl = -a3, f_al = a1), the platoon leader's speed
// taken as the radar's v + dv.
CfPartials PathLaw::LineariseCooperative(const Observation& obs, double vl) const {
  (void)vl;  // the law is linear
  if (!obs.has_leader) return PlexeCcPartials(obs.v, p_.acc.cc);
  const PathGains g = PathGainsOf(p_);
  CfPartials d;
  d.f_s = -g.a5;
  d.f_dv = -g.a4;
  d.f_v = g.a3;
  d.f_vl = -g.a3;
  d.f_al = g.a1;
  return d;
}

FollowerTransfer PathLaw::PlatoonTransfer(const Observation& eq, double lag_s) const {
  (void)eq;  // a linear law
  const PathGains g = PathGainsOf(p_);
  FollowerGains k;
  k.k_s = -g.a5;
  k.k_v = g.a3 + g.a4;
  k.k_p = -g.a3;
  k.k_pa = g.a1;
  return LaggedFollowerTransfer(k, lag_s, "Rajamani 2012 eq. 7.41, the platoon leader's terms cancelled");
}

std::string PathLaw::Describe() const {
  return "PATH C1=" + FormatNumber(p_.c1) + " xi=" + FormatNumber(p_.xi) +
         " omegaN=" + FormatNumber(p_.omega_n) + " spacing=" + FormatNumber(p_.spacing) +
         " minGap=" + FormatNumber(p_.acc.min_gap);
}

std::shared_ptr<const CarFollowingLaw> PathLaw::WithLargerGaps(double extra_gap_m,
                                                              double extra_time_gap_s) const {
  (void)extra_gap_m;
  (void)extra_time_gap_s;
  return nullptr;  // a constant-spacing law has no time gap to widen
}

LawEntry PathLawEntry() {
  LawEntry e;
  e.name = "PATH";
  e.attributes = {"c1",     "xi",    "omegaN",         "constSpacing", "minGap",  "accHeadwayTime",
                  "lambda", "standstillGap", "ccDesiredSpeed", "kp", "ccAccel", "ccDecel"};
  e.v2v_link = true;
  e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
    PathParams p;
    p.c1 = r.Double("c1", p.c1);
    p.xi = r.Double("xi", p.xi);
    p.omega_n = r.Double("omegaN", p.omega_n);
    p.spacing = r.Double("constSpacing", p.spacing);
    p.acc = ReadPlexeAccParams(r);
    return std::make_shared<PathLaw>(p);
  };
  return e;
}

}  // namespace accattack
