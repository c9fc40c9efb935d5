#pragma once

#include <memory>
#include <string>

#include "model/car_following.h"
#include "model/law_registry.h"
#include "model/plexe_acc.h"

namespace accattack {

// <controller model="PlexeACC">: Plexe's ACC in SUMO 1.15's MSCFModel_CC (model/plexe_acc.h),
// min(cruise control, Rajamani's constant-time-gap ACC). Radar only, no memory; closed-form
// partials per mode; the conservative fallback widens the standstill gap and h.
class PlexeAccLaw final : public CarFollowingLaw {
 public:
  explicit PlexeAccLaw(const PlexeAccParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override { return PlexeAccStep(obs, p_).accel; }
  double EquilibriumSpacing(double v) const override { return PlexeAccEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "PlexeACC"; }
  std::string Describe() const override;
  RdcPartials Linearise(const Observation& obs) const override {
    return RadarPartials(PlexeAccPartials(obs, p_));
  }
  std::string Mode(const Observation& obs) const override {
    return PlexeAccStep(obs, p_).mode == PlexeAccMode::kAcc ? "ACC" : "cruise control";
  }
  std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double extra_gap_m,
                                                       double extra_time_gap_s) const override;
  const PlexeAccParams& params() const { return p_; }

 private:
  PlexeAccParams p_;
};

// The cruise-control attributes Plexe's laws share (ccDesiredSpeed: default the controller's
// speedMax; kp, ccAccel, ccDecel: MSCFModel_CC's vType defaults).
PlexeCcParams ReadPlexeCcParams(const LawAttributes& r);
// Plexe's ACC as PlexeACC reads it (accHeadwayTime, lambda, standstillGap, minGap and the
// cruise control's), also the fallback of PATH and Flatbed.
PlexeAccParams ReadPlexeAccParams(const LawAttributes& r);

// model="PlexeACC": accHeadwayTime, lambda, standstillGap, minGap and the cruise control's.
LawEntry PlexeAccLawEntry();

}  // namespace accattack
