#pragma once

#include <limits>
#include <memory>
#include <string>

#include "model/observation.h"
#include "model/partials.h"
#include "model/string_transfer.h"
#include "model/v2v.h"

namespace accattack {

// Everything a law may read in one control step besides its parameters and its memory.
struct LawInput {
  LawInput() = default;
  LawInput(const Observation& o, double a, const V2vInput& b = {}, const V2vInput& head = {})
      : obs(o), own_accel(a), v2v(b), platoon_leader(head) {}
  Observation obs;         // radar (true or falsified)
  double own_accel = 0.0;  // own realised acceleration over the last step [m/s^2]
  V2vInput v2v;            // the leader's beacon (cooperative laws)
  // The platoon leader's beacon, for a law that reads it (ReadsBeaconsOf(kPlatoonLeader));
  // not received otherwise.
  V2vInput platoon_leader;
};

// What a law remembers from one step to the next, one per controlled vehicle and owned by it
// (CarFollowingLaw::NewState, made at insertion: SUMO's state then). SUMO's ACC/CACC keep
// which law they used last (ACC_ControlMode / CACC_ControlMode) for their hysteresis; laws
// without memory have none (NewState returns null). Each law defines its own derived type and
// reads it back with a static_cast: a state is only ever handed to a law of the class that made
// it (the fallbacks' conservative law is the own law's class, WithLargerGaps; the takeover
// driver's IDM keeps nothing).
class LawState {
 public:
  virtual ~LawState() = default;
  // Overwrites this state with `other` (a state of the same law class); allocates nothing (an
  // integrator's stage evaluates the law on a scratch copy of the vehicle's state).
  virtual void CopyFrom(const LawState& other) = 0;
};

// The vType facts of a vehicle and of its leader that a law's own safe-speed override reads
// (SUMO's followSpeed): they belong to the vehicles, not to the law's parameters.
struct SafeSpeedFacts {
  double decel = 4.5;            // own vType decel [m/s^2], > 0
  double emergency_decel = 9.0;  // own vType emergencyDecel [m/s^2], >= decel
  double leader_decel = 4.5;     // the leader's vType decel (SUMO: its apparentDecel) [m/s^2]
  double step_s = 0.1;           // the run's step [s], > 0
};

// A car-following law bound to its parameters, and everything the rest of the tool asks of a
// law: its step and memory, its safe-speed cap, its equilibrium, its linearisation for the
// analysis (check, linearize), its description and modes for the reports, and the widened law
// of the conservative fallback. The maths lives in pure functions (OvrvAccel, IdmAccel,
// SumoAccStep, ...); each law class (model/laws/) wraps one of them, and the registry
// (model/law_registry.h) maps <controller model="..."> to it. No code outside a law's own files
// asks which law it is. A law object is immutable and may be shared by many vehicles:
// per-vehicle state lives in the LawState it makes.
class CarFollowingLaw {
 public:
  virtual ~CarFollowingLaw() = default;
  // Memoryless, radar-only evaluation (analysis, equilibria, laws without modes).
  virtual double Accel(const Observation& obs) const = 0;
  // This law's memory for one vehicle, as at insertion; null for a law that keeps nothing.
  virtual std::unique_ptr<LawState> NewState() const { return nullptr; }
  // One control step: reads `in` and `state` (what NewState made for this vehicle), updates
  // `state`, returns the acceleration. A null `state` evaluates the law as a following
  // vehicle's (a modal law's gap-law memory) and keeps nothing. Laws without memory or V2V
  // inputs use in.obs only.
  virtual double Step(const LawInput& in, LawState* state) const {
    (void)state;
    return Accel(in.obs);
  }
  // True for laws that read in.v2v (CACC-like): the pipeline must then feed beacons.
  virtual bool UsesV2v() const { return false; }
  // The V2V topology the law reads: whose beacons it needs a link to (the run session declares
  // one per topology in the V2V channel). The predecessor's for every law that UsesV2v; a law
  // that also reads its platoon leader's (in.platoon_leader: PATH, Flatbed) says so here.
  virtual bool ReadsBeaconsOf(LinkTopology topology) const {
    return topology == LinkTopology::kPredecessor && UsesV2v();
  }
  // The step length a discrete-time law's gains are for [s] (SUMO's CACC: per-step gains);
  // 0 for a continuous-time law. A run must step at it (the run session refuses otherwise).
  virtual double StepLength() const { return 0.0; }
  // The law's own cap on the next speed [m/s] (SUMO's followSpeed override, docs/laws.md "SUMO
  // semantics"), from what the law is fed this step and the vehicles' facts; +inf for a law
  // without one. The pipeline's safe-speed stage applies it before the actuator limits.
  virtual double SafeSpeedCap(const Observation& obs, const SafeSpeedFacts& facts) const {
    (void)obs;
    (void)facts;
    return std::numeric_limits<double>::infinity();
  }
  // True if SafeSpeedCap can bind (a per-step speed cap: refused on an integrating engine).
  virtual bool CapsSpeed() const { return false; }
  // Equilibrium spacing at speed v [m].
  virtual double EquilibriumSpacing(double v) const = 0;
  virtual std::string Name() const = 0;
  // One line for reports (acc-attack check): the name and, where it helps, the parameters.
  virtual std::string Describe() const { return Name(); }

  // --- Analysis (analysis/linearization.h). ---
  // Partials of Accel in (s, dv, v) at `obs` (seed eq. 2.6), in the mode active at `obs` with
  // the gap-law memory; a cooperative law is taken behind a leader whose beacon agrees with the
  // radar (v_l = v + dv), its f_vl folded into f_dv and f_v. Closed form where the law has one;
  // this default is central differences of Accel (Richardson, step 1e-3 max(1, |x|)).
  virtual RdcPartials Linearise(const Observation& obs) const;
  // A cooperative law's partials at a radar observation and a beacon leader speed vl [m/s]
  // (f_vl separate; al = 0). The default (a law that reads no beacon) throws InvalidInput.
  virtual CfPartials LineariseCooperative(const Observation& obs, double vl) const;
  // The platoon's string transfer of this law at the equilibrium `eq` behind an engine lag of
  // lag_s [s] (model/string_transfer.h; check's platoon string stability). The default is the
  // memoryless law's from its partials (a cooperative law's with the beacon agreeing with the
  // radar, its acceleration term f_al included); a law with memory, an own-acceleration term or
  // platoon-leader terms gives its own.
  virtual FollowerTransfer PlatoonTransfer(const Observation& eq, double lag_s) const;
  // A piecewise law's spacing error at `obs` [m], whose zero is a mode boundary its equilibria
  // lie on (SUMO's ACC and CACC); NaN for a law without one.
  virtual double ModeBoundaryError(const Observation& obs) const {
    (void)obs;
    return std::numeric_limits<double>::quiet_NaN();
  }
  // The mode a piecewise law is in at `obs` with the gap-law memory (a cooperative law: its
  // beacon agreeing with the radar), as check's notes name it; "" for a law without modes.
  virtual std::string Mode(const Observation& obs) const {
    (void)obs;
    return "";
  }

  // --- The conservative fallback (pipeline/fallback.h). ---
  // This law with its standstill gap + extra_gap_m and its time gap + extra_time_gap_s, of the
  // same class (it accepts this law's state); null for a law with no single standstill gap and
  // time gap to widen. Throws InvalidInput when a widened parameter leaves its range.
  virtual std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double extra_gap_m,
                                                               double extra_time_gap_s) const {
    (void)extra_gap_m;
    (void)extra_time_gap_s;
    return nullptr;
  }
};

}  // namespace accattack
