#pragma once

#include <limits>
#include <string>
#include <vector>

#include "analysis/derivative.h"
#include "attack/sensor_attack.h"
#include "model/car_following.h"
#include "model/idm.h"
#include "model/observation.h"
#include "model/ovrv.h"
#include "model/partials.h"

namespace accattack {

// Partials of a law at an observation with a leader: the law's own (CarFollowingLaw::Linearise:
// closed forms for OVRV, IDM, ACC, CACC and linear, central differences for an expression law
// and for any law without a closed form), in the mode active at `obs` with the gap-law memory.
// A cooperative law (CACC, an expression in vl/al) is taken behind a leader whose beacon agrees
// with the radar, v_l = v + dv, so its f_vl folds into f_dv and f_v.
// At a spacing error within kModeBoundaryTolerance of 0 (every equilibrium of SUMO's ACC and
// CACC lies on that mode boundary) the partials are those just above it, e = +1e-9 m: gap
// closing for ACC, cooperative gap control for CACC, the branch a follower settling from a
// larger gap stays in (docs/laws.md, "piecewise laws").
RdcPartials LawPartials(const CarFollowingLaw& law, const Observation& obs);

// The observation LawPartials linearises at: `obs` moved to e = +1e-9 m when a piecewise law's
// spacing error (CarFollowingLaw::ModeBoundaryError) is within kModeBoundaryTolerance of 0;
// otherwise `obs`.
inline constexpr double kModeBoundaryTolerance = 1e-6;  // [m]
Observation AtModeBoundary(const CarFollowingLaw& law, Observation obs);

// A cooperative law's partials at a radar observation and a beacon leader speed vl [m/s]
// (f_vl separate; al = 0; CarFollowingLaw::LineariseCooperative). Throws InvalidInput for a law
// that reads no beacon.
CfPartials CooperativeLawPartials(const CarFollowingLaw& law, const Observation& obs, double vl);

// The law's acceleration at a perceived observation; a cooperative law also reads the beacon:
// leader speed vl and acceleration al (own acceleration 0, gap-law memory). Laws without V2V
// ignore both.
double AttackedLawValue(const CarFollowingLaw& law, const Observation& perceived, double vl,
                        double al = 0.0);

// d(perceived x)/d(true x) of one falsified measurement: 1 + g'(x) for additive attacks (seed
// eq. 3.9), g(x) + x g'(x) for multiplicative ones (eq. 3.21); exactly 1 when g is absent.
// g is evaluated only inside [lo, hi].
// A tabulated g (Expression::table) has exact slopes: at a knot `derivative` is the right-hand
// one and `derivative_left` the left-hand one (equal elsewhere, and for every other g).
struct PerceivedSlope {
  double value = std::numeric_limits<double>::quiet_NaN();
  double derivative = std::numeric_limits<double>::quiet_NaN();  // g'(x) (0 when g absent)
  double error = std::numeric_limits<double>::infinity();        // error estimate of value
  bool trusted = false;
  double derivative_left = std::numeric_limits<double>::quiet_NaN();
  double value_left = std::numeric_limits<double>::quiet_NaN();
};
PerceivedSlope PerceivedMeasurementSlope(const Expression* g, AttackType type, double x, double lo,
                                         double hi, const DerivativeOptions& opt = {});

// The measurement the attacked controller perceives: x + g(x) or x g(x) (x when g is absent).
double PerceivedMeasurement(const Expression* g, AttackType type, double x);

// RDC partials of the attacked law F(s, dv, v) = f(P1(s), P2(dv), v) (seed eq. 3.1 / 3.20) at
// the true observation `truth`: the law's partials at the perceived observation times the
// perceived slopes (eq. 3.9-3.10, 3.21-3.22). `attack` may be null (the plain law). The
// derivatives of g use the domains s in [0, inf), dv in (-inf, inf) unless given.
// An attack that is not of the paper's form at every instant is evaluated at `clock` of its
// time profile (SensorAttack::Effective). When a perceived measurement also reads the other
// measurement or own speed (SensorAttack::CrossCoupled: the consistent pair, g1(s, dv, v)),
// the chain rule has cross terms, estimated by Ridders' differences of SensorAttack::Apply:
//   beta1 = f_s dP1/ds + f_dv dP2/ds, beta2 = f_s dP1/ddv + f_dv dP2/ddv,
//   beta3 = f_v + f_s dP1/dv + f_dv dP2/dv.
struct AttackedPartials {
  RdcPartials partials;
  PerceivedSlope spacing;         // dP1/ds
  PerceivedSlope relative_speed;  // dP2/ddv
  // Cross terms (0 unless CrossCoupled): dP1/ddv, dP1/dv, dP2/ds, dP2/dv.
  double p1_dv = 0.0, p1_v = 0.0, p2_s = 0.0, p2_v = 0.0;
  Observation perceived;
  bool trusted = false;  // both slopes trusted and every partial finite
};
struct MeasurementDomains {
  double s_lo = 0.0;
  double s_hi = std::numeric_limits<double>::infinity();
  double dv_lo = -std::numeric_limits<double>::infinity();
  double dv_hi = std::numeric_limits<double>::infinity();
};
AttackedPartials AttackedLawPartials(const CarFollowingLaw& law, const SensorAttack* attack,
                                     const Observation& truth, const DerivativeOptions& opt = {},
                                     const MeasurementDomains& domains = {},
                                     const AttackClock& clock = AttackClock{});
// The same with the effective functions already made: g1, g2 are `attack`'s
// SensorAttack::Effective at `truth` and `clock` (null: absent, or no leader), so that a caller
// that also needs them (the per-step stealth tally) makes them once.
AttackedPartials AttackedLawPartials(const CarFollowingLaw& law, const SensorAttack* attack,
                                     const Observation& truth, const DerivativeOptions& opt,
                                     const MeasurementDomains& domains, const AttackClock& clock,
                                     const Expression* g1, const Expression* g2);

// Equilibrium of the attacked vehicle at speed v: spacings s in [s_lo, s_hi] with
// F(s, 0, v) = 0, i.e. f(P1(s), P2(0), v) = 0. For OVRV (eq. 3.7) this is the perceived-spacing
// equation P1(s) = eta + tau v - (k2/k1) P2(0), which is s + g1(s) = eta + tau v (additive) or
// s g1(s) = eta + tau v (multiplicative) when g2(0) = 0.
struct AttackedEquilibrium {
  double speed = 0.0;  // v [m/s]
  double nominal_spacing = std::numeric_limits<double>::quiet_NaN();  // unattacked law [m]
  std::vector<double> roots;  // every root found in [s_lo, s_hi], ascending [m]
  bool exists = false;
  double spacing = std::numeric_limits<double>::quiet_NaN();  // the root nearest the nominal [m]
  double perceived_spacing = std::numeric_limits<double>::quiet_NaN();  // P1(spacing) [m]
  double perceived_relative_speed = std::numeric_limits<double>::quiet_NaN();  // P2(0) [m/s]
  std::string note;  // why there is none, or which root was chosen
};
// An attack that is not of the paper's form at every instant is taken at `clock` (the check
// uses its steady profile time); with cross terms the perceived observation is
// SensorAttack::Apply of (s, 0, v).
AttackedEquilibrium FindAttackedEquilibrium(const CarFollowingLaw& law, const SensorAttack* attack,
                                            double v, double s_lo, double s_hi, long samples,
                                            const AttackClock& clock = AttackClock{});

// The rational-driving and collision-avoidance conditions on the attacked law itself (seed
// eq. 3.8 and 3.13-3.14), which C and D imply only for attacks of the paper's form: with a time
// profile or cross terms, at each point of a grid over (s, dv, v) and profile clocks,
// 0 < beta1~ <= beta1, 0 < beta2~ <= beta2 and beta3~ < 0, where beta~ are the attacked law's
// partials (AttackedLawPartials) and beta the law's own at the perceived observation.
struct AttackedLawScan {
  long points = 0;               // grid points with finite, trusted partials
  long untrusted = 0;            // partials not finite or not reliably estimated
  long rational_violations = 0;  // beta1~ <= 0, beta2~ <= 0 or beta3~ >= 0 (eq. 3.8)
  long collision_violations = 0; // beta1~ > beta1 or beta2~ > beta2 (eq. 3.13-3.14)
  RdcPartials min, max;          // ranges of beta1~, beta2~, beta3~
  // The worst point of each kind: where (s, dv, v, tau, rho) and what it violated.
  std::string rational_witness, collision_witness;
};
AttackedLawScan ScanAttackedLaw(const CarFollowingLaw& law, const SensorAttack& attack,
                                const std::vector<double>& s, const std::vector<double>& dv,
                                const std::vector<double>& v,
                                const std::vector<AttackClock>& clocks,
                                const DerivativeOptions& opt = {});

}  // namespace accattack
