#pragma once

#include <memory>
#include <string>

#include "model/car_following.h"
#include "model/law_registry.h"
#include "model/plexe_acc.h"

namespace accattack {

// Segata's "flatbed" controller (Segata et al., Plexe; MSCFModel_CC::_flatbed, activeController
// FLATBED, "ccac" 6) as SUMO 1.15 runs it: with gap = s - minGap (SUMO's gap2pred), the own
// realised acceleration a of the last step (veh->getAcceleration()), the predecessor's speed
// v_p and the platoon leader's v_L from their beacons,
//   u = -ka a + kv (v_p - v) + kp (gap - d - h (v - v_L)).
// A constant-spacing law (d at equal speeds); h weighs the speed difference to the leader.
// Defaults: MSCFModel_CC's vType defaults.
struct FlatbedParams {
  double ka = 2.4;  // flatbedKa: gain on the own acceleration [-], >= 0
  double kv = 0.6;  // flatbedKv: gain on the predecessor's speed difference [1/s], >= 0
  double kp = 12.0; // flatbedKp: gain on the spacing error [1/s^2], > 0
  double h = 4.0;   // flatbedH: [s], >= 0
  double d = 5.0;   // flatbedD: the desired gap [m], >= 0
  // Without both beacons fresh: Plexe's ACC with these parameters (accHeadwayTime, lambda,
  // standstillGap); its minGap and cruise control are Flatbed's too.
  PlexeAccParams acc;

  void Validate() const;
};

// One step: the controller with both beacons received; Plexe's ACC with either missing; the
// cruise control without a leader. Memoryless (it reads the own acceleration).
double FlatbedAccel(const Observation& obs, double own_accel, const V2vInput& pred,
                    const V2vInput& leader, const FlatbedParams& p);

// <controller model="Flatbed">: reads its predecessor's and its platoon leader's beacons.
// Accel(obs), the analysis' memoryless view, is the controller at a = 0 behind a predecessor
// whose beacon agrees with the radar (v_p = v + dv) and a platoon leader moving with it
// (v_L = v + dv).
class FlatbedLaw final : public CarFollowingLaw {
 public:
  explicit FlatbedLaw(const FlatbedParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override;
  double Step(const LawInput& in, LawState* state) const override {
    (void)state;
    return FlatbedAccel(in.obs, in.own_accel, in.v2v, in.platoon_leader, p_);
  }
  bool UsesV2v() const override { return true; }
  bool ReadsBeaconsOf(LinkTopology topology) const override {
    (void)topology;  // the predecessor's and the platoon leader's
    return true;
  }
  double EquilibriumSpacing(double v) const override {
    (void)v;
    return p_.acc.min_gap + p_.d;
  }
  std::string Name() const override { return "Flatbed"; }
  std::string Describe() const override;
  RdcPartials Linearise(const Observation& obs) const override;
  CfPartials LineariseCooperative(const Observation& obs, double vl) const override;
  // u = -ka a + kv (v_p - v) + kp (s - minGap - d - h (v - v_L)): k_s = kp, k_v = -kv - kp h,
  // k_p = kv, k_a = -ka (the platoon leader's kp h v_L cancels) behind the lag tau.
  FollowerTransfer PlatoonTransfer(const Observation& eq, double lag_s) const override;
  const FlatbedParams& params() const { return p_; }

 private:
  FlatbedParams p_;
};

// model="Flatbed": flatbedKa, flatbedKv, flatbedKp, flatbedH, flatbedD, minGap, the ACC
// fallback's accHeadwayTime, lambda, standstillGap, the cruise control's; the V2V receiver.
LawEntry FlatbedLawEntry();

}  // namespace accattack
