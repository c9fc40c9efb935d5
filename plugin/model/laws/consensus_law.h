#pragma once

#include <memory>
#include <string>

#include "model/car_following.h"
#include "model/law_registry.h"
#include "model/plexe_acc.h"

namespace accattack {

// Santini et al.'s consensus controller (Santini, Salvi, Valente, Pescapè, Segata, Lo Cigno,
// "A consensus-based approach for platooning with inter-vehicular communications", IEEE
// INFOCOM 2015) as SUMO 1.15's MSCFModel_CC::_consensus runs it (activeController CONSENSUS,
// "ccac" 5), for the topology acc-attack's channel can feed: the vehicle's one neighbour is its
// predecessor (SUMO: position 1 of a platoon of two, "ccvp" 1, "ccps" 2, the predecessor's data
// as vehicle 0, "ccvd"). With the radar's bumper-to-bumper spacing s, the predecessor's speed
// v_p from its beacon and the step dt (SUMO predicts both positions one step ahead),
//   u = ( -b (v - v_p) + K (s + (v_p - v) dt - d - h v_p) ) / 1000
// (the front-to-front distance minus the desired h v_p + length + d of d_i_j: the length
// cancels). Defaults: CC_VehicleVariables' defaultB[1], defaultK[1][0], defaultH[0] and d_i_j's
// hard-coded 15 m. SUMO's default 8-car topology (every vehicle i >= 2 also weighs its distance
// to the platoon leader, K[i][0] = 80) needs the leader's position, which no beacon carries
// (docs/laws.md, "Consensus").
struct ConsensusParams {
  double b = 1800.0;  // consensusB: the speed-error gain, x 1/1000 [1/s], > 0
  double k = 460.0;   // consensusK: the distance-error gain, x 1/1000 [1/s^2], > 0
  double h = 0.8;     // consensusH: the time headway [s], >= 0
  double d = 15.0;    // consensusD: the standstill gap (d_i_j's "+ 15") [m], >= 0
  double step_s = 0.1;  // dt: the run's step (the one-step position prediction) [s], > 0
  // Without the predecessor's beacon fresh (none yet, lost, older than beaconTimeout): Plexe's
  // ACC with these parameters; its minGap and cruise control are Consensus' too.
  PlexeAccParams acc;

  void Validate() const;
};

// One step: the consensus law with the predecessor's beacon received; Plexe's ACC without it;
// the cruise control without a leader. Memoryless.
double ConsensusAccel(const Observation& obs, const V2vInput& pred, const ConsensusParams& p);

// <controller model="Consensus">: reads its predecessor's beacon only. Accel(obs), the
// analysis' memoryless view, is the law behind a predecessor whose beacon agrees with the
// radar (v_p = v + dv).
class ConsensusLaw final : public CarFollowingLaw {
 public:
  explicit ConsensusLaw(const ConsensusParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override;
  double Step(const LawInput& in, LawState* state) const override {
    (void)state;
    return ConsensusAccel(in.obs, in.v2v, p_);
  }
  bool UsesV2v() const override { return true; }
  // Its gains include the step (the one-step prediction, K dt / 1000 on the speed difference).
  double StepLength() const override { return p_.step_s; }
  // u = 0 at v_p = v: s = d + h v (no minGap: SUMO's consensus reads positions, not gap2pred).
  double EquilibriumSpacing(double v) const override { return p_.d + p_.h * v; }
  std::string Name() const override { return "Consensus"; }
  std::string Describe() const override;
  RdcPartials Linearise(const Observation& obs) const override;
  CfPartials LineariseCooperative(const Observation& obs, double vl) const override;
  std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double extra_gap_m,
                                                       double extra_time_gap_s) const override;
  const ConsensusParams& params() const { return p_; }

 private:
  ConsensusParams p_;
};

// model="Consensus": consensusB, consensusK, consensusH, consensusD, minGap, the ACC fallback's
// accHeadwayTime, lambda, standstillGap, the cruise control's; the V2V receiver.
LawEntry ConsensusLawEntry();

}  // namespace accattack
