// PATH's CACC as SUMO 1.15's MSCFModel_CC runs it (model/laws/path_law.h): hand-computed values
// of Rajamani's eq. 7.39 with MSCFModel_CC's defaults, its fallback and its refusals.
#include <gtest/gtest.h>

#include <string>

#include "model/laws/path_law.h"
#include "model/plexe_acc.h"
#include "util/error.h"

namespace accattack {
namespace {

// Defaults C1 0.5, xi 1, omegaN 0.2: a1 = a2 = 0.5, a3 = -(2 - 0.5) 0.2 = -0.3,
// a4 = -0.2 * 0.5 = -0.1, a5 = -0.04.
TEST(Path, GainsAndOneStepByHand) {
  const PathParams p;
  const PathGains g = PathGainsOf(p);
  EXPECT_DOUBLE_EQ(g.a1, 0.5);
  EXPECT_DOUBLE_EQ(g.a2, 0.5);
  EXPECT_NEAR(g.a3, -0.3, 1e-15);
  EXPECT_NEAR(g.a4, -0.1, 1e-15);
  EXPECT_NEAR(g.a5, -0.04, 1e-15);
  // s 10 (gap 7.5, eps = -2.5), v 25, predecessor 24 m/s at -1 m/s^2, leader 23 m/s at 0.4:
  // 0.5 (-1) + 0.5 (0.4) - 0.3 (1) - 0.1 (2) - 0.04 (-2.5) = -0.7.
  const Observation obs{10.0, -2.0, 25.0, true};  // the radar's dv is not read
  EXPECT_NEAR(PathAccel(obs, {true, 24.0, -1.0}, {true, 23.0, 0.4}, p), -0.7, 1e-14);
  // Either beacon missing: Plexe's ACC on the radar (h 1.5, lambda 0.1).
  const double acc = PlexeAccStep(obs, p.acc).accel;
  EXPECT_DOUBLE_EQ(PathAccel(obs, {}, {true, 23.0, 0.4}, p), acc);
  EXPECT_DOUBLE_EQ(PathAccel(obs, {true, 24.0, -1.0}, {}, p), acc);
  // No leader: the cruise control.
  EXPECT_DOUBLE_EQ(PathAccel({0.0, 0.0, 29.5, false}, {}, {}, p), 0.5);
}

TEST(Path, LawReadsBothTopologiesEquilibriumAndPartials) {
  const PathLaw law{PathParams{}};
  EXPECT_TRUE(law.UsesV2v());
  EXPECT_TRUE(law.ReadsBeaconsOf(LinkTopology::kPredecessor));
  EXPECT_TRUE(law.ReadsBeaconsOf(LinkTopology::kPlatoonLeader));
  EXPECT_DOUBLE_EQ(law.EquilibriumSpacing(25.0), 7.5);  // minGap + 5 at any speed
  EXPECT_NEAR(law.Accel({7.5, 0.0, 25.0, true}), 0.0, 1e-15);
  // Step reads the platoon leader's beacon from LawInput.
  LawInput in{{10.0, -2.0, 25.0, true}, 0.0, {true, 24.0, -1.0}, {true, 23.0, 0.4}};
  EXPECT_NEAR(law.Step(in, nullptr), -0.7, 1e-14);
  const RdcPartials d = law.Linearise({7.5, 0.0, 25.0, true});
  EXPECT_NEAR(d.f_s, 0.04, 1e-15);
  EXPECT_NEAR(d.f_dv, 0.4, 1e-15);
  EXPECT_NEAR(d.f_v, 0.0, 1e-15);
  const CfPartials c = law.LineariseCooperative({7.5, 0.0, 25.0, true}, 25.0);
  EXPECT_NEAR(c.f_vl, 0.3, 1e-15);
  EXPECT_NEAR(c.f_al, 0.5, 1e-15);
  // A constant-spacing law has no time gap for the conservative fallback to widen.
  EXPECT_FALSE(PathLaw(PathParams{}).WithLargerGaps(1.0, 0.0));
}

TEST(Path, ValidateNamesFieldAndValue) {
  PathParams p;
  p.xi = 0.9;
  try {
    p.Validate();
    FAIL() << "xi 0.9 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("PATH: xi = 0.9, expected >= 1"), std::string::npos)
        << e.what();
  }
  p = PathParams{};
  p.c1 = 1.5;
  EXPECT_THROW(p.Validate(), InvalidInput);
  p = PathParams{};
  p.omega_n = 0.0;
  EXPECT_THROW(p.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
