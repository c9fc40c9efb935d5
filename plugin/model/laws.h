#pragma once

#include <string>

#include "model/car_following.h"
#include "model/linear.h"
#include "model/sumo_acc.h"
#include "model/sumo_cacc.h"

namespace accattack {

// <controller model="ACC">: SUMO 1.15's MSCFModel_ACC (model/sumo_acc.h). Accel(obs) is the
// memoryless view with the gap-law memory (what a following vehicle has); Step keeps SUMO's
// speed/gap-control hysteresis in LawMemory.
class SumoAccLaw final : public CarFollowingLaw {
 public:
  explicit SumoAccLaw(const SumoAccParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override {
    return SumoAccStep(obs, SumoAccState{true}, p_).accel;
  }
  double Step(const LawInput& in, LawMemory& memory) const override {
    const SumoAccResult r = SumoAccStep(in.obs, SumoAccState{memory.gap_control}, p_);
    memory.gap_control = r.next.gap_control;
    return r.accel;
  }
  double EquilibriumSpacing(double v) const override { return SumoAccEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "ACC"; }
  const SumoAccParams& params() const { return p_; }

 private:
  SumoAccParams p_;
};

// <controller model="CACC">: SUMO 1.15's MSCFModel_CACC (model/sumo_cacc.h). Accel(obs) is the
// memoryless view the analysis uses: cooperative, behind a leader whose beacon agrees with the
// radar (v_l = v + dv), own acceleration 0, gap-control memory; Step reads the beacon (none:
// the ACC fallback), the own acceleration and the hysteresis memory.
class SumoCaccLaw final : public CarFollowingLaw {
 public:
  explicit SumoCaccLaw(const SumoCaccParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override {
    return SumoCaccStep(obs, 0.0, V2vInput{obs.has_leader, obs.v + obs.dv, 0.0},
                        SumoCaccState{true}, p_)
        .accel;
  }
  double Step(const LawInput& in, LawMemory& memory) const override {
    const SumoCaccResult r =
        SumoCaccStep(in.obs, in.own_accel, in.v2v, SumoCaccState{memory.gap_control}, p_);
    memory.gap_control = r.next.gap_control;
    return r.accel;
  }
  bool UsesV2v() const override { return true; }
  double StepLength() const override { return p_.step_s; }
  // The cooperative equilibrium (a CACC leader); behind a non-CACC leader the ACC one applies.
  double EquilibriumSpacing(double v) const override { return SumoCaccEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "CACC"; }
  const SumoCaccParams& params() const { return p_; }

 private:
  SumoCaccParams p_;
};

// <controller model="linear">: a = k_s (s - s0 - h v) + k_v dv (model/linear.h).
class LinearLaw final : public CarFollowingLaw {
 public:
  explicit LinearLaw(const LinearParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override { return LinearAccel(obs, p_); }
  double EquilibriumSpacing(double v) const override { return LinearEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "linear"; }
  const LinearParams& params() const { return p_; }

 private:
  LinearParams p_;
};

}  // namespace accattack
