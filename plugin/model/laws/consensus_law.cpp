#include "model/laws/consensus_law.h"

#include "model/laws/plexe_acc_law.h"
#include "model/validate.h"
#include "util/error.h"

namespace accattack {

void ConsensusParams::Validate() const {
  RequirePositive("Consensus", "consensusB", b);
  RequirePositive("Consensus", "consensusK", k);
  RequireNonNegative("Consensus", "consensusH", h);
  RequireNonNegative("Consensus", "consensusD", d);
  RequirePositive("Consensus", "step-length", step_s);
  acc.Validate();
}

double ConsensusAccel(const Observation& obs, const V2vInput& pred, const ConsensusParams& p) {
  if (!obs.has_leader) return PlexeCcAccel(obs.v, p.acc.cc);
  if (!pred.received) return PlexeAccStep(obs, p.acc).accel;
  // MSCFModel_CC::_consensus with one neighbour (j = 0, index 1, d_i = 1), in its order of
  // operations: speedError, desiredDistance (d_i_j: h v_0 + length + 15), actualDistance (the
  // predicted front-to-front distance: the radar's gap plus the predecessor's length, moved by
  // both vehicles' speeds over one step; the length cancels against d_i_j's).
  const double speed_error = -p.b * (obs.v - pred.leader_speed);
  const double desired = -p.k * (p.h * pred.leader_speed + p.d);
  const double actual = p.k * (obs.s + (pred.leader_speed - obs.v) * p.step_s);
  return (speed_error + desired + actual) / 1000;
}

double ConsensusLaw::Accel(const Observation& obs) const {
  return ConsensusAccel(obs, V2vInput{obs.has_leader, obs.v + obs.dv, 0.0}, p_);
}

// With v_p = v + dv: f_s = K, f_dv = b + K (dt - h), f_v = -K h (all / 1000).
RdcPartials ConsensusLaw::Linearise(const Observation& obs) const {
  return AgreeingBeaconPartials(LineariseCooperative(obs, obs.v + obs.dv));
}

// The predecessor's beacon speed vl apart: f_vl = (b + K (dt - h)) / 1000, f_dv = 0 (the law
// reads no radar speed), f_v = -(b + K dt) / 1000; no beacon acceleration is read.
CfPartials ConsensusLaw::LineariseCooperative(const Observation& obs, double vl) const {
  (void)vl;  // the law is linear
  CfPartials d;
  if (!obs.has_leader) return PlexeCcPartials(obs.v, p_.acc.cc);
  d.f_s = p_.k / 1000;
  d.f_v = -(p_.b + p_.k * p_.step_s) / 1000;
  d.f_vl = (p_.b + p_.k * (p_.step_s - p_.h)) / 1000;
  return d;
}

std::string ConsensusLaw::Describe() const {
  return "Consensus b=" + FormatNumber(p_.b) + " K=" + FormatNumber(p_.k) +
         " h=" + FormatNumber(p_.h) + " d=" + FormatNumber(p_.d);
}

std::shared_ptr<const CarFollowingLaw> ConsensusLaw::WithLargerGaps(
    double extra_gap_m, double extra_time_gap_s) const {
  ConsensusParams q = p_;
  q.d += extra_gap_m;
  q.h += extra_time_gap_s;
  return std::make_shared<ConsensusLaw>(q);
}

LawEntry ConsensusLawEntry() {
  LawEntry e;
  e.name = "Consensus";
  e.attributes = {"consensusB",    "consensusK",     "consensusH", "consensusD",
                  "minGap",        "accHeadwayTime", "lambda",     "standstillGap",
                  "ccDesiredSpeed", "kp",            "ccAccel",    "ccDecel"};
  e.v2v_link = true;
  e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
    ConsensusParams p;
    p.b = r.Double("consensusB", p.b);
    p.k = r.Double("consensusK", p.k);
    p.h = r.Double("consensusH", p.h);
    p.d = r.Double("consensusD", p.d);
    p.step_s = r.step_length();
    p.acc = ReadPlexeAccParams(r);
    return std::make_shared<ConsensusLaw>(p);
  };
  return e;
}

}  // namespace accattack
