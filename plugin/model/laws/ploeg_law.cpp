#include "model/laws/ploeg_law.h"

#include "model/laws/plexe_acc_law.h"
#include "util/error.h"

namespace accattack {

double PloegLaw::Step(const LawInput& in, LawState* state) const {
  auto* s = static_cast<PloegLawState*>(state);
  if (s == nullptr) return PloegSteadyCommand(in.obs, in.own_accel, in.v2v, p_);
  s->u = PloegCommand(in.obs, in.own_accel, in.v2v, s->u, p_);
  return s->u;
}

std::string PloegLaw::Describe() const {
  return "Ploeg h=" + FormatNumber(p_.h) + " kp=" + FormatNumber(p_.kp) +
         " kd=" + FormatNumber(p_.kd) + " standstill=" + FormatNumber(p_.standstill_gap) +
         " minGap=" + FormatNumber(p_.min_gap);
}

std::shared_ptr<const CarFollowingLaw> PloegLaw::WithLargerGaps(double extra_gap_m,
                                                               double extra_time_gap_s) const {
  PloegParams q = p_;
  q.standstill_gap += extra_gap_m;
  q.h += extra_time_gap_s;
  return std::make_shared<PloegLaw>(q);
}

LawEntry PloegLawEntry() {
  LawEntry e;
  e.name = "Ploeg";
  e.attributes = {"ploegH", "ploegKp", "ploegKd", "standstillGap", "minGap",
                  "ccDesiredSpeed", "kp", "ccAccel", "ccDecel"};
  e.v2v_link = true;
  e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
    PloegParams p;
    p.h = r.Double("ploegH", p.h);
    p.kp = r.Double("ploegKp", p.kp);
    p.kd = r.Double("ploegKd", p.kd);
    p.standstill_gap = r.Double("standstillGap", p.standstill_gap);
    p.min_gap = r.Double("minGap", p.min_gap);
    p.step_s = r.step_length();
    p.cc = ReadPlexeCcParams(r);
    return std::make_shared<PloegLaw>(p);
  };
  return e;
}

}  // namespace accattack
