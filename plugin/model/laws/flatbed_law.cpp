#include "model/laws/flatbed_law.h"

#include "model/laws/plexe_acc_law.h"
#include "model/validate.h"
#include "util/error.h"

namespace accattack {

void FlatbedParams::Validate() const {
  RequireNonNegative("Flatbed", "flatbedKa", ka);
  RequireNonNegative("Flatbed", "flatbedKv", kv);
  RequirePositive("Flatbed", "flatbedKp", kp);
  RequireNonNegative("Flatbed", "flatbedH", h);
  RequireNonNegative("Flatbed", "flatbedD", d);
  acc.Validate();
}

double FlatbedAccel(const Observation& obs, double own_accel, const V2vInput& pred,
                    const V2vInput& leader, const FlatbedParams& p) {
  if (!obs.has_leader) return PlexeCcAccel(obs.v, p.acc.cc);
  if (!pred.received || !leader.received) return PlexeAccStep(obs, p.acc).accel;
  const double gap = obs.s - p.acc.min_gap;
  // MSCFModel_CC::_flatbed, in its order of operations.
  return -p.ka * own_accel + p.kv * (pred.leader_speed - obs.v) +
         p.kp * (gap - p.d - p.h * (obs.v - leader.leader_speed));
}

double FlatbedLaw::Accel(const Observation& obs) const {
  const V2vInput agreeing{obs.has_leader, obs.v + obs.dv, 0.0};
  return FlatbedAccel(obs, 0.0, agreeing, agreeing, p_);
}

// With v_p = v_L = v + dv: f_s = kp, f_dv = kv + kp h, f_v = 0 (constant spacing).
RdcPartials FlatbedLaw::Linearise(const Observation& obs) const {
  return AgreeingBeaconPartials(LineariseCooperative(obs, obs.v + obs.dv));
}

// The predecessor's beacon speed vl apart (f_vl = kv; the beacon's acceleration is not read),
// the platoon leader's speed taken as the radar's v + dv.
CfPartials FlatbedLaw::LineariseCooperative(const Observation& obs, double vl) const {
  (void)vl;  // the law is linear
  CfPartials d;
  if (!obs.has_leader) return PlexeCcPartials(obs.v, p_.acc.cc);
  d.f_s = p_.kp;
  d.f_dv = p_.kp * p_.h;
  d.f_v = -p_.kv;
  d.f_vl = p_.kv;
  return d;
}

FollowerTransfer FlatbedLaw::PlatoonTransfer(const Observation& eq, double lag_s) const {
  (void)eq;  // a linear law
  FollowerGains k;
  k.k_s = p_.kp;
  k.k_v = -p_.kv - p_.kp * p_.h;
  k.k_p = p_.kv;
  k.k_a = -p_.ka;
  return LaggedFollowerTransfer(k, lag_s, "Flatbed, the platoon leader's term cancelled");
}

std::string FlatbedLaw::Describe() const {
  return "Flatbed ka=" + FormatNumber(p_.ka) + " kv=" + FormatNumber(p_.kv) +
         " kp=" + FormatNumber(p_.kp) + " h=" + FormatNumber(p_.h) + " d=" + FormatNumber(p_.d) +
         " minGap=" + FormatNumber(p_.acc.min_gap);
}

LawEntry FlatbedLawEntry() {
  LawEntry e;
  e.name = "Flatbed";
  e.attributes = {"flatbedKa",      "flatbedKv", "flatbedKp",     "flatbedH",
                  "flatbedD",       "minGap",    "accHeadwayTime", "lambda",
                  "standstillGap",  "ccDesiredSpeed", "kp",       "ccAccel", "ccDecel"};
  e.v2v_link = true;
  e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
    FlatbedParams p;
    p.ka = r.Double("flatbedKa", p.ka);
    p.kv = r.Double("flatbedKv", p.kv);
    p.kp = r.Double("flatbedKp", p.kp);
    p.h = r.Double("flatbedH", p.h);
    p.d = r.Double("flatbedD", p.d);
    p.acc = ReadPlexeAccParams(r);
    return std::make_shared<FlatbedLaw>(p);
  };
  return e;
}

}  // namespace accattack
