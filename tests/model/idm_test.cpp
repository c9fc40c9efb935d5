#include <gtest/gtest.h>

#include <cmath>

#include "model/idm.h"
#include "util/error.h"

namespace accattack {
namespace {

TEST(Idm, MatchesEquations34And35) {
  const IdmParams p;  // seed Table 1
  const double s = 30.0, dv = -2.0, v = 20.0;
  const double s_star = 2.0 + std::max(0.0, v * 1.5 - v * dv / (2.0 * std::sqrt(1.4 * 2.0)));
  const double expected = 1.4 * (1.0 - std::pow(v / 30.0, 4) - (s_star / s) * (s_star / s));
  EXPECT_DOUBLE_EQ(IdmAccel({s, dv, v, true}, p), expected);
}

TEST(Idm, DesiredGapNeverBelowS0) {
  const IdmParams p;
  // A fast-receding leader makes v T - v dv / (2 sqrt(ab)) negative: s* = s0.
  const double a = IdmAccel({10.0, 30.0, 5.0, true}, p);
  EXPECT_DOUBLE_EQ(a, 1.4 * (1.0 - std::pow(5.0 / 30.0, 4) - (2.0 / 10.0) * (2.0 / 10.0)));
}

TEST(Idm, EquilibriumSpacingGivesZeroAcceleration) {
  const IdmParams p;
  for (double v : {5.0, 15.0, 21.0, 28.0}) {
    const double s = IdmEquilibriumSpacing(v, p);
    EXPECT_NEAR(IdmAccel({s, 0.0, v, true}, p), 0.0, 1e-12) << "v=" << v;
  }
  EXPECT_NEAR(IdmEquilibriumSpacing(21.0, p), 33.5 / std::sqrt(1.0 - std::pow(0.7, 4)), 1e-12);
  EXPECT_THROW(IdmEquilibriumSpacing(30.0, p), InvalidInput);
}

TEST(Idm, FreeRoadWithoutLeader) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(IdmAccel({0.0, 0.0, 0.0, false}, p), 1.4);
  EXPECT_DOUBLE_EQ(IdmAccel({0.0, 0.0, 30.0, false}, p), 0.0);
}

TEST(Idm, ValidateRejectsNonPositiveAcceleration) {
  IdmParams p;
  p.a = 0.0;
  EXPECT_THROW(p.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
