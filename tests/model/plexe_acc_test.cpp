// Plexe's ACC as SUMO 1.15's MSCFModel_CC runs it (model/plexe_acc.h): hand-computed values
// of Rajamani's eq. 6.18 and 5.5 with MSCFModel_CC's defaults.
#include <gtest/gtest.h>

#include <string>

#include "model/laws/plexe_acc_law.h"
#include "model/plexe_acc.h"
#include "util/error.h"

namespace accattack {
namespace {

// Defaults: h 1.5 s, lambda 0.1, standstill 2 m, minGap 2.5 m, v_des 30, kp 1, cc +-1.5.
TEST(PlexeAcc, ValuesByHand) {
  const PlexeAccParams p;
  // gap 27.5: a = -(1/1.5) (25 - 23 + 0.1 (-27.5 + 37.5 + 2)) = -3.2 / 1.5; cc = 1.5.
  PlexeAccResult r = PlexeAccStep({30.0, -2.0, 25.0, true}, p);
  EXPECT_NEAR(r.accel, -3.2 / 1.5, 1e-15);
  EXPECT_EQ(r.mode, PlexeAccMode::kAcc);
  // gap 57.5: a_acc = 1.8 / 1.5 = 1.2 < cc = 1.5: the ACC.
  EXPECT_NEAR(PlexeAccStep({60.0, 0.0, 25.0, true}, p).accel, 1.2, 1e-15);
  // gap 77.5: a_acc = 3.8 / 1.5 > 1.5: the cruise control (its clamp).
  r = PlexeAccStep({80.0, 0.0, 25.0, true}, p);
  EXPECT_DOUBLE_EQ(r.accel, 1.5);
  EXPECT_EQ(r.mode, PlexeAccMode::kCruise);
  // Above v_des the CC brakes (its clamp -1.5) although the ACC would accelerate (2.867).
  EXPECT_DOUBLE_EQ(PlexeAccStep({100.0, 0.0, 35.0, true}, p).accel, -1.5);
  // No leader, and beyond 250 m of gap: the CC, kp (v_des - v) unclamped at 29.5 m/s.
  EXPECT_DOUBLE_EQ(PlexeAccStep({0.0, 0.0, 29.5, false}, p).accel, 0.5);
  // Closing in at 25 m/s: beyond 250 m of gap the CC (1) although the ACC asks for
  // (1/1.5)(-25 + 0.1 (250.5 - 45.5)) = -3; at 249.5 m the ACC's -4.6 / 1.5.
  EXPECT_DOUBLE_EQ(PlexeAccStep({253.0, -25.0, 29.0, true}, p).accel, 1.0);
  EXPECT_NEAR(PlexeAccStep({252.0, -25.0, 29.0, true}, p).accel, -4.6 / 1.5, 1e-14);
  EXPECT_EQ(PlexeCcAccel(10.0, p.cc), 1.5);
}

TEST(PlexeAcc, EquilibriumPartialsAndLaw) {
  PlexeAccParams p;
  p.headway_s = 1.2;
  p.lambda = 0.2;
  const PlexeAccLaw law(p);
  for (double v : {5.0, 20.0, 29.0}) {
    const double s = law.EquilibriumSpacing(v);
    EXPECT_DOUBLE_EQ(s, 2.5 + 2.0 + 1.2 * v);
    EXPECT_NEAR(law.Accel({s, 0.0, v, true}), 0.0, 1e-14);
  }
  const Observation at{30.0, -0.5, 20.0, true};
  const RdcPartials d = law.Linearise(at);
  EXPECT_DOUBLE_EQ(d.f_s, 0.2 / 1.2);
  EXPECT_DOUBLE_EQ(d.f_dv, 1.0 / 1.2);
  EXPECT_DOUBLE_EQ(d.f_v, -0.2);
  const RdcPartials n = law.CarFollowingLaw::Linearise(at);
  EXPECT_NEAR(n.f_s, d.f_s, 1e-9);
  EXPECT_NEAR(n.f_dv, d.f_dv, 1e-9);
  EXPECT_NEAR(n.f_v, d.f_v, 1e-9);
  EXPECT_EQ(law.Mode(at), "ACC");
  EXPECT_EQ(law.Mode({200.0, 0.0, 20.0, true}), "cruise control");
  const RdcPartials cc = law.Linearise({0.0, 0.0, 29.5, false});
  EXPECT_DOUBLE_EQ(cc.f_v, -1.0);
  EXPECT_FALSE(law.UsesV2v());
  EXPECT_DOUBLE_EQ(law.WithLargerGaps(1.0, 0.3)->EquilibriumSpacing(10.0), 5.5 + 15.0);
}

TEST(PlexeAcc, ValidateNamesFieldAndValue) {
  PlexeAccParams p;
  p.lambda = -1.0;
  try {
    const PlexeAccLaw law(p);
    (void)law;
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("PlexeACC: lambda = -1"), std::string::npos) << e.what();
  }
  p = PlexeAccParams{};
  p.cc.desired_speed = 0.0;
  EXPECT_THROW(p.Validate(), InvalidInput);
  p = PlexeAccParams{};
  p.headway_s = 0.0;
  EXPECT_THROW(p.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
