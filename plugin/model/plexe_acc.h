#pragma once

#include "model/observation.h"
#include "model/partials.h"

namespace accattack {

// Plexe's cruise control (SUMO 1.15 MSCFModel_CC::_cc; Rajamani, "Vehicle Dynamics and
// Control", 2nd ed. 2012, eq. 5.5 with K_i = 0 and bounds on the acceleration):
// a = clamp(-kp (v - v_des), -cc_decel, cc_accel). Plexe drives with it without a leader
// (and its ACC with it when it asks for less than the ACC law, below).
struct PlexeCcParams {
  // ccDesiredSpeed (Plexe's vehicle parameter "ccds"; SUMO's CC_VehicleVariables default is
  // 14 m/s, which Plexe's users always set: here the controller's speedMax) [m/s], > 0.
  double desired_speed = 30.0;
  double kp = 1.0;        // vType `kp` (MSCFModel_CC myKp, default 1.0) [1/s], > 0
  double cc_accel = 1.5;  // vType `ccAccel` (default 1.5) [m/s^2], > 0
  double cc_decel = 1.5;  // vType `ccDecel` (default 1.5) [m/s^2], > 0

  // Throws InvalidInput naming the field, value and violated constraint; `what` names the law.
  void Validate(const char* what) const;
};

// clamp(-kp (v - v_des), -cc_decel, cc_accel) [m/s^2].
double PlexeCcAccel(double v, const PlexeCcParams& p);
// Its partials: f_v = -kp while unclamped, else none (the cruise control of every Plexe law's
// no-leader case).
CfPartials PlexeCcPartials(double v, const PlexeCcParams& p);

// Plexe's ACC (SUMO 1.15 MSCFModel_CC::_acc and the ACC case of _v; Rajamani 2012 eq. 6.18,
// the constant-time-gap law): with gap = s - minGap (SUMO's gap2pred),
//   a_acc = -(1/h) (v - v_l + lambda (-gap + h v + standstill)),
//   a = a_cc            if gap > cc_gap or a_cc < a_acc (and without a leader),
//     = a_acc           otherwise,
// i.e. min(a_cc, a_acc) within 250 m. It reads the radar only (v_l = v + dv); no memory.
struct PlexeAccParams {
  double headway_s = 1.5;        // h: Plexe's accHeadwayTime (vehicle parameter "ccaht",
                                 // CC_VehicleVariables default 1.5) [s], > 0
  double lambda = 0.1;           // vType `lambda` (default 0.1) [1/s], > 0
  double standstill_gap = 2.0;   // the "+ 2" of _acc (hard-coded in SUMO) [m], >= 0
  double min_gap = 2.5;          // vType minGap, subtracted from the spacing (gap2pred) [m], >= 0
  double cc_gap = 250.0;         // beyond this gap2pred the CC drives (hard-coded 250) [m], > 0
  PlexeCcParams cc;              // the cruise control

  void Validate() const;
};

enum class PlexeAccMode { kCruise, kAcc };

struct PlexeAccResult {
  double accel = 0.0;  // [m/s^2]
  PlexeAccMode mode = PlexeAccMode::kCruise;
};

PlexeAccResult PlexeAccStep(const Observation& obs, const PlexeAccParams& p);

// Per mode: ACC (lambda/h, 1/h, -lambda); CC (0, 0, -kp, or 0 where clamped).
CfPartials PlexeAccPartials(const Observation& obs, const PlexeAccParams& p);

// minGap + standstill + h v [m] (a_acc = 0 at dv = 0; the ACC mode below v_des).
double PlexeAccEquilibriumSpacing(double v, const PlexeAccParams& p);

}  // namespace accattack
