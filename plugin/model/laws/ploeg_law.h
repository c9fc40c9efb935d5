#pragma once

#include <memory>
#include <string>

#include "model/car_following.h"
#include "model/law_registry.h"
#include "model/ploeg.h"

namespace accattack {

// Ploeg's memory: its own command of the last step u_{k-1} [m/s^2] (SUMO's
// CC_VehicleVariables::controllerAcceleration), 0 at insertion.
struct PloegLawState final : LawState {
  double u = 0.0;
  void CopyFrom(const LawState& other) override {
    u = static_cast<const PloegLawState&>(other).u;
  }
};

// <controller model="Ploeg">: Ploeg et al.'s CACC as SUMO 1.15's MSCFModel_CC runs it
// (model/ploeg.h). Step integrates u' with the run's step (a discrete-time law: StepLength),
// reading the radar, the own acceleration and the predecessor's beacon acceleration; without a
// beacon the feed-forward is 0. Accel(obs) is the command's fixed point at a = 0, a_p = 0 (the
// analysis' memoryless view); the conservative fallback widens r and h.
class PloegLaw final : public CarFollowingLaw {
 public:
  explicit PloegLaw(const PloegParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override {
    return PloegSteadyCommand(obs, 0.0, V2vInput{}, p_);
  }
  std::unique_ptr<LawState> NewState() const override {
    return std::make_unique<PloegLawState>();
  }
  double Step(const LawInput& in, LawState* state) const override;
  bool UsesV2v() const override { return true; }
  double StepLength() const override { return p_.step_s; }
  double EquilibriumSpacing(double v) const override { return PloegEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "Ploeg"; }
  std::string Describe() const override;
  RdcPartials Linearise(const Observation& obs) const override {
    return AgreeingBeaconPartials(PloegPartials(obs, p_));
  }
  CfPartials LineariseCooperative(const Observation& obs, double vl) const override {
    (void)vl;  // Ploeg reads the beacon's acceleration only
    return PloegPartials(obs, p_);
  }
  std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double extra_gap_m,
                                                       double extra_time_gap_s) const override;
  // Ploeg et al. 2011's closed loop with the predecessor's realised acceleration as the
  // feed-forward (what the beacons carry) behind the lag tau:
  //   Gamma(p) = (p^2 + kd p + kp) / ((h p + 1)(tau p^3 + p^2 + kd p + kp))
  // (1 / (h p + 1) without a lag); its note gives the smallest string-stable h (PloegMinH).
  FollowerTransfer PlatoonTransfer(const Observation& eq, double lag_s) const override;
  const PloegParams& params() const { return p_; }

 private:
  PloegParams p_;
};

// The smallest h for which |Gamma(j w)| <= 1 at every w (PlatoonTransfer's Gamma) with gains
// kp, kd behind the lag tau [s]: h_min^2 = max_w (2 kd tau w^2 - tau^2 w^4) / ((kp - w^2)^2 +
// (kd w - tau w^3)^2) (expand |Gamma|^2 <= 1); 0 without a lag. The max is taken over a
// logarithmic grid of 4001 w in [1e-4, 1e2] rad/s (the numerator is negative above
// w^2 = 2 kd / tau).
double PloegMinH(double kp, double kd, double tau);

// model="Ploeg": ploegH, ploegKp, ploegKd, standstillGap, minGap, the cruise control's
// attributes (no leader); the V2V receiver.
LawEntry PloegLawEntry();

}  // namespace accattack
