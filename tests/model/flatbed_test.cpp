// Segata's Flatbed controller as SUMO 1.15's MSCFModel_CC runs it (model/laws/flatbed_law.h):
// hand-computed values with MSCFModel_CC's defaults, its fallback and its refusals.
#include <gtest/gtest.h>

#include <string>

#include "model/laws/flatbed_law.h"
#include "model/plexe_acc.h"
#include "util/error.h"

namespace accattack {
namespace {

// Defaults ka 2.4, kv 0.6, kp 12, h 4, d 5, minGap 2.5.
TEST(Flatbed, OneStepByHand) {
  const FlatbedParams p;
  // s 10 (gap 7.5), v 25, a 0.5, predecessor 24 m/s, leader 24.5 m/s:
  // -2.4 (0.5) + 0.6 (-1) + 12 (7.5 - 5 - 4 (0.5)) = -1.2 - 0.6 + 6 = 4.2.
  const Observation obs{10.0, -2.0, 25.0, true};  // the radar's dv is not read
  EXPECT_NEAR(FlatbedAccel(obs, 0.5, {true, 24.0, 0.0}, {true, 24.5, 0.0}, p), 4.2, 1e-13);
  // Either beacon missing: Plexe's ACC on the radar.
  const double acc = PlexeAccStep(obs, p.acc).accel;
  EXPECT_DOUBLE_EQ(FlatbedAccel(obs, 0.5, {}, {true, 24.5, 0.0}, p), acc);
  EXPECT_DOUBLE_EQ(FlatbedAccel(obs, 0.5, {true, 24.0, 0.0}, {}, p), acc);
  EXPECT_DOUBLE_EQ(FlatbedAccel({0.0, 0.0, 29.5, false}, 0.0, {}, {}, p), 0.5);
}

TEST(Flatbed, LawReadsBothTopologiesEquilibriumAndPartials) {
  const FlatbedLaw law{FlatbedParams{}};
  EXPECT_TRUE(law.ReadsBeaconsOf(LinkTopology::kPlatoonLeader));
  EXPECT_DOUBLE_EQ(law.EquilibriumSpacing(25.0), 7.5);
  EXPECT_NEAR(law.Accel({7.5, 0.0, 25.0, true}), 0.0, 1e-15);
  const LawInput in{{10.0, -2.0, 25.0, true}, 0.5, {true, 24.0, 0.0}, {true, 24.5, 0.0}};
  EXPECT_NEAR(law.Step(in, nullptr), 4.2, 1e-13);
  const RdcPartials d = law.Linearise({7.5, 0.0, 25.0, true});
  EXPECT_NEAR(d.f_s, 12.0, 1e-15);
  EXPECT_NEAR(d.f_dv, 48.6, 1e-13);
  EXPECT_NEAR(d.f_v, 0.0, 1e-15);
  FlatbedParams bad;
  bad.kp = 0.0;
  try {
    bad.Validate();
    FAIL() << "flatbedKp 0 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("flatbedKp"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace accattack
