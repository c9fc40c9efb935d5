#include "model/laws/plexe_acc_law.h"

#include "util/error.h"

namespace accattack {

std::string PlexeAccLaw::Describe() const {
  return "PlexeACC h=" + FormatNumber(p_.headway_s) + " lambda=" + FormatNumber(p_.lambda) +
         " standstill=" + FormatNumber(p_.standstill_gap) + " minGap=" +
         FormatNumber(p_.min_gap) + " vdes=" + FormatNumber(p_.cc.desired_speed);
}

std::shared_ptr<const CarFollowingLaw> PlexeAccLaw::WithLargerGaps(double extra_gap_m,
                                                                  double extra_time_gap_s) const {
  PlexeAccParams q = p_;
  q.standstill_gap += extra_gap_m;
  q.headway_s += extra_time_gap_s;
  return std::make_shared<PlexeAccLaw>(q);
}

PlexeCcParams ReadPlexeCcParams(const LawAttributes& r) {
  PlexeCcParams c;
  c.desired_speed = r.Double("ccDesiredSpeed", r.speed_max());
  c.kp = r.Double("kp", c.kp);
  c.cc_accel = r.Double("ccAccel", c.cc_accel);
  c.cc_decel = r.Double("ccDecel", c.cc_decel);
  return c;
}

PlexeAccParams ReadPlexeAccParams(const LawAttributes& r) {
  PlexeAccParams p;
  p.headway_s = r.Double("accHeadwayTime", p.headway_s);
  p.lambda = r.Double("lambda", p.lambda);
  p.standstill_gap = r.Double("standstillGap", p.standstill_gap);
  p.min_gap = r.Double("minGap", p.min_gap);
  p.cc = ReadPlexeCcParams(r);
  return p;
}

LawEntry PlexeAccLawEntry() {
  LawEntry e;
  e.name = "PlexeACC";
  e.attributes = {"accHeadwayTime", "lambda", "standstillGap", "minGap",
                  "ccDesiredSpeed", "kp",     "ccAccel",       "ccDecel"};
  e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
    return std::make_shared<PlexeAccLaw>(ReadPlexeAccParams(r));
  };
  return e;
}

}  // namespace accattack
