#include "model/laws/ploeg_law.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "model/laws/plexe_acc_law.h"
#include "util/error.h"

namespace accattack {

double PloegLaw::Step(const LawInput& in, LawState* state) const {
  auto* s = static_cast<PloegLawState*>(state);
  if (s == nullptr) return PloegSteadyCommand(in.obs, in.own_accel, in.v2v, p_);
  s->u = PloegCommand(in.obs, in.own_accel, in.v2v, s->u, p_);
  return s->u;
}

double PloegMinH(double kp, double kd, double tau) {
  if (!(tau > 0.0)) return 0.0;
  double worst = 0.0;
  constexpr int kPoints = 4001;
  for (int i = 0; i < kPoints; ++i) {
    const double w = std::pow(10.0, -4.0 + 6.0 * i / (kPoints - 1));
    const double w2 = w * w;
    const double re = kp - w2, im = kd * w - tau * w2 * w;
    worst = std::max(worst, (2 * kd * tau * w2 - tau * tau * w2 * w2) / (re * re + im * im));
  }
  return std::sqrt(worst);
}

FollowerTransfer PloegLaw::PlatoonTransfer(const Observation& eq, double lag_s) const {
  (void)eq;  // a linear law
  const double h = p_.h, kp = p_.kp, kd = p_.kd, tau = lag_s;
  FollowerTransfer t;
  t.num = {1.0, kd, kp};
  t.den = {h * tau, h + tau, h * kd + 1.0, h * kp + kd, kp};  // (h p + 1)(tau p^3 + ...)
  t.model = "Ploeg et al. 2011, the predecessor's realised acceleration as feed-forward";
  const double h_min = PloegMinH(kp, kd, tau);
  char bound[32];
  std::snprintf(bound, sizeof bound, "%.4g", h_min);
  t.note = "string-stable iff ploegH >= " + std::string(bound) + " s (behind actuatorLag " +
           FormatNumber(tau) + " s with ploegKp " + FormatNumber(kp) + ", ploegKd " +
           FormatNumber(kd) + "); ploegH is " + FormatNumber(h);
  return t;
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
