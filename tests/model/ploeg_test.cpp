// Ploeg's CACC as SUMO 1.15's MSCFModel_CC runs it (model/ploeg.h, model/laws/ploeg_law.h):
// hand-computed steps of the published law (Ploeg et al. 2011, Euler-discretised as _ploeg).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/laws/ploeg_law.h"
#include "model/ploeg.h"
#include "util/error.h"

namespace accattack {
namespace {

// Defaults: h 0.5 s, kp 0.2, kd 0.7, r 2 m, minGap 2.5 m, dt 0.1 s.
TEST(Ploeg, OneStepByHand) {
  const PloegParams p;
  // gap = 20 - 2.5 = 17.5; e = 17.5 - (2 + 0.5 * 25) = 3; e' = -1 - 0.5 * 0.4 = -1.2;
  // target = 0.2 * 3 + 0.7 * -1.2 + a_p.
  const Observation obs{20.0, -1.0, 25.0, true};
  // a_p = -0.6: target -0.84; u = 0.3 + (1 / 0.5) (-0.3 - 0.84) 0.1 = 0.072.
  EXPECT_NEAR(PloegCommand(obs, 0.4, V2vInput{true, 24.0, -0.6, 0.0}, 0.3, p), 0.072, 1e-15);
  // No beacon: a_p = 0, target -0.24; u = 0.3 + 2 (-0.54) 0.1 = 0.192.
  EXPECT_NEAR(PloegCommand(obs, 0.4, V2vInput{}, 0.3, p), 0.192, 1e-15);
  // The beacon's speed is not read (SUMO takes v_p from the radar).
  EXPECT_EQ(PloegCommand(obs, 0.4, V2vInput{true, 99.0, -0.6, 0.0}, 0.3, p),
            PloegCommand(obs, 0.4, V2vInput{true, 24.0, -0.6, 0.0}, 0.3, p));
  EXPECT_NEAR(PloegSteadyCommand(obs, 0.4, V2vInput{true, 24.0, -0.6, 0.0}, p), -0.84, 1e-15);
}

TEST(Ploeg, ConstantInputIsAFirstOrderLagWithTimeConstantH) {
  // h u' = -u + T: per step u_k - T = (1 - dt/h)(u_{k-1} - T) = 0.8 (u_{k-1} - T).
  const PloegParams p;
  const Observation obs{30.0, 0.5, 20.0, true};
  const V2vInput beacon{true, 20.5, 1.0, 0.0};
  const double target = 0.2 * (27.5 - 12.0) + 0.7 * 0.5 + 1.0;  // 4.45
  const PloegLaw law(p);
  auto state = law.NewState();
  double u = 0.0;
  for (int k = 1; k <= 20; ++k) {
    u = law.Step({obs, 0.0, beacon}, state.get());
    EXPECT_NEAR(u, target * (1.0 - std::pow(0.8, k)), 1e-12) << "step " << k;
  }
  // A null state evaluates the fixed point and keeps nothing.
  EXPECT_NEAR(law.Step({obs, 0.0, beacon}, nullptr), target, 1e-15);
  EXPECT_NEAR(law.Step({obs, 0.0, beacon}, state.get()),
              target * (1.0 - std::pow(0.8, 21)), 1e-12);
}

TEST(Ploeg, StateCopiesAndNoLeaderIsPlexesCruiseControl) {
  const PloegLaw law(PloegParams{});
  auto a = law.NewState();
  auto b = law.NewState();
  static_cast<PloegLawState&>(*a).u = 1.25;
  b->CopyFrom(*a);
  EXPECT_EQ(static_cast<PloegLawState&>(*b).u, 1.25);
  // No leader: clamp(-1 (29 - 30), -1.5, 1.5) = 1; the memory then holds it.
  EXPECT_DOUBLE_EQ(law.Step({{0.0, 0.0, 29.0, false}, 0.0, {}}, a.get()), 1.0);
  EXPECT_DOUBLE_EQ(static_cast<PloegLawState&>(*a).u, 1.0);
  EXPECT_DOUBLE_EQ(law.Accel({0.0, 0.0, 35.0, false}), -1.5);
}

TEST(Ploeg, EquilibriumAndPartials) {
  PloegParams p;
  p.h = 0.7;
  p.kp = 0.3;
  p.kd = 0.9;
  const PloegLaw law(p);
  for (double v : {0.0, 14.0, 27.8}) {
    const double s = law.EquilibriumSpacing(v);
    EXPECT_DOUBLE_EQ(s, 2.5 + 2.0 + 0.7 * v);
    EXPECT_NEAR(law.Accel({s, 0.0, v, true}), 0.0, 1e-14);
  }
  const RdcPartials d = law.Linearise({25.0, 0.4, 20.0, true});
  EXPECT_DOUBLE_EQ(d.f_s, 0.3);
  EXPECT_DOUBLE_EQ(d.f_dv, 0.9);
  EXPECT_DOUBLE_EQ(d.f_v, -0.3 * 0.7);
  // Against the interface's central differences of Accel.
  const RdcPartials n = law.CarFollowingLaw::Linearise({25.0, 0.4, 20.0, true});
  EXPECT_NEAR(n.f_s, d.f_s, 1e-9);
  EXPECT_NEAR(n.f_dv, d.f_dv, 1e-9);
  EXPECT_NEAR(n.f_v, d.f_v, 1e-9);
  const CfPartials c = law.LineariseCooperative({25.0, 0.4, 20.0, true}, 20.4);
  EXPECT_EQ(c.f_vl, 0.0);
  EXPECT_EQ(c.f_al, 1.0);
  EXPECT_TRUE(law.UsesV2v());
  EXPECT_DOUBLE_EQ(law.StepLength(), 0.1);
  const auto wide = law.WithLargerGaps(3.0, 0.5);
  EXPECT_DOUBLE_EQ(wide->EquilibriumSpacing(10.0), 2.5 + 5.0 + 1.2 * 10.0);
}

TEST(Ploeg, ValidateNamesFieldAndValue) {
  PloegParams p;
  p.kp = 0.0;
  try {
    const PloegLaw law(p);
    (void)law;
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Ploeg: ploegKp = 0"), std::string::npos) << e.what();
  }
  p = PloegParams{};
  p.h = 0.05;  // below the 0.1 s step
  try {
    p.Validate();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ploegH = 0.05, expected >= the run's step-length 0.1"),
              std::string::npos)
        << e.what();
  }
  p = PloegParams{};
  p.kd = -0.1;
  EXPECT_THROW(p.Validate(), InvalidInput);
  p = PloegParams{};
  p.cc.cc_decel = 0.0;
  EXPECT_THROW(p.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
