#pragma once

#include "model/observation.h"
#include "model/partials.h"
#include "model/plexe_acc.h"
#include "model/v2v.h"

namespace accattack {

// Ploeg's CACC (Ploeg, Scheepers, van Nunen, van de Wouw and Nijmeijer, "Design and
// experimental evaluation of cooperative adaptive cruise control", IEEE ITSC 2011, eq. 5-7:
// spacing policy d_r = r + h v, e = d - d_r, and the controller
//   h u' = -u + kp e + kd e' + u_p,   e' = v_p - v - h a),
// as SUMO 1.15's MSCFModel_CC::_ploeg discretises it with one explicit Euler step of the
// simulation step dt:
//   u_k = u_{k-1} + (dt/h) (-u_{k-1} + kp (gap - (r + h v)) + kd (v_p - v - h a) + a_p),
// with gap = s - minGap (SUMO's gap2pred), v_p = v + dv from the radar (SUMO's predSpeed: not
// the beacon), a the vehicle's own realised acceleration of the last step
// (veh->getAcceleration()), a_p the predecessor's acceleration from its beacon and u_{k-1} the
// law's own command of the last step (vars->controllerAcceleration). Defaults: MSCFModel_CC's.
struct PloegParams {
  double h = 0.5;               // time headway (vType ploegH, default 0.5) [s], > 0
  double kp = 0.2;              // gain on the spacing error (ploegKp, default 0.2) [1/s^2], > 0
  double kd = 0.7;              // gain on its derivative (ploegKd, default 0.7) [1/s], >= 0
  double standstill_gap = 2.0;  // r: the "2 +" of _ploeg (hard-coded in SUMO) [m], >= 0
  double min_gap = 2.5;         // vType minGap, subtracted from the spacing (gap2pred) [m], >= 0
  double step_s = 0.1;          // dt: the Euler step of u' (the run's step) [s], > 0, <= h
  // Without a leader within sensor range: Plexe's cruise control (SUMO's _v would take the
  // gap as DBL_MAX there and ask for the vType's full acceleration).
  PlexeCcParams cc;

  void Validate() const;
};

// One step of the controller: u_k from u_{k-1} (the law's memory, 0 at insertion as SUMO's).
// Without a beacon (none yet, lost, timed out) a_p = 0: Ploeg's law without its feed-forward,
// a one-vehicle look-ahead PD controller with the same h (docs/laws.md, "Ploeg"). Without a
// leader: Plexe's cruise control (the memory then holds it).
double PloegCommand(const Observation& obs, double own_accel, const V2vInput& beacon,
                    double u_prev, const PloegParams& p);

// The command the controller settles to for a constant input (u' = 0):
// kp (gap - r - h v) + kd (dv - h a) + a_p; the memoryless view the analysis uses.
double PloegSteadyCommand(const Observation& obs, double own_accel, const V2vInput& beacon,
                          const PloegParams& p);

// Partials of the steady command at a = 0 in (s, dv, v), f_vl = 0 (the beacon's speed is not
// read) and f_al = 1; without a leader the cruise control's.
CfPartials PloegPartials(const Observation& obs, const PloegParams& p);

// minGap + r + h v [m] (e = 0).
double PloegEquilibriumSpacing(double v, const PloegParams& p);

}  // namespace accattack
