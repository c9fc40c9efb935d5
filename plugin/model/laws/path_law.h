#pragma once

#include <memory>
#include <string>

#include "model/car_following.h"
#include "model/law_registry.h"
#include "model/plexe_acc.h"

namespace accattack {

// PATH's CACC (Rajamani, Vehicle Dynamics and Control, 2nd ed. 2012, eq. 7.39) as SUMO 1.15's
// MSCFModel_CC::_cacc runs it (activeController CACC, "ccac" 2): with gap = s - minGap (SUMO's
// gap2pred), eps = spacing - gap, the predecessor's speed v_p and acceleration a_p and the
// platoon leader's v_L and a_L from their beacons,
//   u = a1 a_p + a2 a_L + a3 (v - v_p) + a4 (v - v_L) + a5 eps,
//   a1 = 1 - C1, a2 = C1, a3 = -(2 xi - C1 (xi + sqrt(xi^2 - 1))) omegaN,
//   a4 = -(xi + sqrt(xi^2 - 1)) omegaN C1, a5 = -omegaN^2
// (a constant-spacing law: no time gap). Defaults: MSCFModel_CC's vType defaults.
struct PathParams {
  double c1 = 0.5;        // C1: the weight of the leader's acceleration (vType c1) [-], in [0, 1]
  double xi = 1.0;        // xi: damping ratio (vType xi) [-], >= 1 (SUMO takes sqrt(xi^2 - 1))
  double omega_n = 0.2;   // omegaN: bandwidth (vType omegaN) [rad/s], > 0
  double spacing = 5.0;   // constSpacing: the desired gap (vType constSpacing) [m], >= 0
  // Without both beacons fresh (none yet, lost, older than beaconTimeout): Plexe's ACC with
  // these parameters (accHeadwayTime, lambda, standstillGap); its minGap and cruise control
  // (ccDesiredSpeed, kp, ccAccel, ccDecel) are PATH's too, the cruise control without a leader.
  PlexeAccParams acc;

  void Validate() const;
};

// The five gains a1..a5 of eq. 7.39 from C1, xi and omegaN (MSCFModel_CC's caccAlpha1..5).
struct PathGains {
  double a1, a2, a3, a4, a5;
};
PathGains PathGainsOf(const PathParams& p);

// One step: the CACC with both beacons received; Plexe's ACC (its cruise control within
// 250 m) with either missing; the cruise control without a leader. Memoryless.
double PathAccel(const Observation& obs, const V2vInput& pred, const V2vInput& leader,
                 const PathParams& p);

// <controller model="PATH">: reads its predecessor's and its platoon leader's beacons
// (ReadsBeaconsOf both). Accel(obs), the analysis' memoryless view, is the CACC behind a
// predecessor whose beacon agrees with the radar (v_p = v + dv, a_p = 0) and a platoon leader
// moving with it (v_L = v + dv, a_L = 0); the conservative fallback widens the spacing.
class PathLaw final : public CarFollowingLaw {
 public:
  explicit PathLaw(const PathParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override;
  double Step(const LawInput& in, LawState* state) const override {
    (void)state;
    return PathAccel(in.obs, in.v2v, in.platoon_leader, p_);
  }
  bool UsesV2v() const override { return true; }
  bool ReadsBeaconsOf(LinkTopology topology) const override {
    (void)topology;  // the predecessor's and the platoon leader's
    return true;
  }
  double EquilibriumSpacing(double v) const override {
    (void)v;
    return p_.acc.min_gap + p_.spacing;
  }
  std::string Name() const override { return "PATH"; }
  std::string Describe() const override;
  RdcPartials Linearise(const Observation& obs) const override;
  CfPartials LineariseCooperative(const Observation& obs, double vl) const override;
  std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double extra_gap_m,
                                                       double extra_time_gap_s) const override;
  // Rajamani eq. 7.41's spacing-error transfer with the platoon leader's terms cancelled
  // (k_s = -a5, k_v = a3 + a4, k_p = -a3, k_pa = a1) behind the lag tau.
  FollowerTransfer PlatoonTransfer(const Observation& eq, double lag_s) const override;
  const PathParams& params() const { return p_; }

 private:
  PathParams p_;
};

// model="PATH": c1, xi, omegaN, constSpacing, minGap, the ACC fallback's accHeadwayTime,
// lambda, standstillGap, the cruise control's; the V2V receiver.
LawEntry PathLawEntry();

}  // namespace accattack
