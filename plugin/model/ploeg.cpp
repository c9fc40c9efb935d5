#include "model/ploeg.h"

#include <string>

#include "model/validate.h"
#include "util/error.h"

namespace accattack {

void PloegParams::Validate() const {
  RequirePositive("Ploeg", "ploegH", h);
  RequirePositive("Ploeg", "ploegKp", kp);
  RequireNonNegative("Ploeg", "ploegKd", kd);
  RequireNonNegative("Ploeg", "standstillGap", standstill_gap);
  RequireNonNegative("Ploeg", "minGap", min_gap);
  RequirePositive("Ploeg", "step-length", step_s);
  // dt/h > 1 overshoots u past its target at every step (the Euler step is unstable for > 2).
  if (step_s > h) {
    throw InvalidInput("Ploeg: ploegH = " + FormatNumber(h) +
                       ", expected >= the run's step-length " + FormatNumber(step_s) +
                       " s (the controller's Euler step dt/h must not exceed 1)");
  }
  cc.Validate("Ploeg");
}

namespace {
// kp (gap - (r + h v)) + kd (v_p - v - h a) + a_p, as _ploeg sums it.
double Target(const Observation& obs, double own_accel, const V2vInput& beacon,
              const PloegParams& p) {
  const double gap = obs.s - p.min_gap;
  const double a_p = beacon.received ? beacon.leader_accel : 0.0;
  return p.kp * (gap - (p.standstill_gap + p.h * obs.v)) +
         p.kd * (obs.dv - p.h * own_accel) + a_p;
}
}  // namespace

double PloegCommand(const Observation& obs, double own_accel, const V2vInput& beacon,
                    double u_prev, const PloegParams& p) {
  if (!obs.has_leader) return PlexeCcAccel(obs.v, p.cc);
  // SUMO: controllerAcceleration + (1 / ploegH * (-controllerAcceleration + ...)) * TS.
  return u_prev + (1 / p.h * (-u_prev + Target(obs, own_accel, beacon, p))) * p.step_s;
}

double PloegSteadyCommand(const Observation& obs, double own_accel, const V2vInput& beacon,
                          const PloegParams& p) {
  if (!obs.has_leader) return PlexeCcAccel(obs.v, p.cc);
  return Target(obs, own_accel, beacon, p);
}

CfPartials PloegPartials(const Observation& obs, const PloegParams& p) {
  CfPartials d;
  if (!obs.has_leader) return PlexeCcPartials(obs.v, p.cc);
  d.f_s = p.kp;
  d.f_dv = p.kd;
  d.f_v = -p.kp * p.h;
  d.f_al = 1.0;
  return d;
}

double PloegEquilibriumSpacing(double v, const PloegParams& p) {
  return p.min_gap + p.standstill_gap + p.h * v;
}

}  // namespace accattack
