#include <gtest/gtest.h>

#include "model/actuator.h"
#include "util/error.h"

namespace accattack {
namespace {

TEST(Actuator, SaturatesAccelerationToPaperBounds) {
  const ActuatorLimits lim;  // [-2.5, 1.4] m/s^2, [0, 30] m/s
  EXPECT_DOUBLE_EQ(SaturateAccel(5.0, lim), 1.4);
  EXPECT_DOUBLE_EQ(SaturateAccel(-9.0, lim), -2.5);
  EXPECT_DOUBLE_EQ(SaturateAccel(0.3, lim), 0.3);
}

TEST(Actuator, NextSpeedIsClippedEulerStep) {
  const ActuatorLimits lim;
  EXPECT_DOUBLE_EQ(NextSpeed(20.0, 1.0, 0.1, lim), 20.1);
  EXPECT_DOUBLE_EQ(NextSpeed(20.0, 3.0, 0.1, lim), 20.14);
  EXPECT_DOUBLE_EQ(NextSpeed(0.1, -2.5, 0.1, lim), 0.0);
  EXPECT_DOUBLE_EQ(NextSpeed(29.99, 1.4, 0.1, lim), 30.0);
}

TEST(Actuator, ValidateRejectsNonPositiveLimits) {
  ActuatorLimits lim;
  lim.decel_max = 0.0;
  EXPECT_THROW(lim.Validate(), InvalidInput);
}


// actuatorLag (Plexe's FirstOrderLagModel): alpha = dt / (lag + dt) = 0.1 / 0.6 = 1/6.
TEST(Actuator, FirstOrderLagByHand) {
  ActuatorLimits lim;
  lim.accel_max = 5.0;
  lim.decel_max = 9.0;
  // No lag: the saturated command (today's actuator).
  EXPECT_DOUBLE_EQ(LaggedAccel(7.0, -3.0, 20.0, 0.1, lim), 5.0);
  EXPECT_DOUBLE_EQ(LaggedAccel(-12.0, 1.0, 20.0, 0.1, lim), -9.0);
  lim.lag_s = 0.5;
  // 1/6 * 3 + 5/6 * (-3) = -2.
  EXPECT_NEAR(LaggedAccel(3.0, -3.0, 20.0, 0.1, lim), -2.0, 1e-15);
  // The command is capped at accel_max before the lag: 1/6 * 5 + 5/6 * 1 = 5/3.
  EXPECT_NEAR(LaggedAccel(11.0, 1.0, 20.0, 0.1, lim), 5.0 / 3.0, 1e-15);
  // ... but not at -decel_max (SUMO's CC lags the raw braking command): 1/6 (-30) + 5/6 (-6) = -10,
  // the engine's output then clamped to -9.
  EXPECT_DOUBLE_EQ(LaggedAccel(-30.0, -6.0, 20.0, 0.1, lim), -9.0);
  EXPECT_NEAR(LaggedAccel(-30.0, 0.0, 20.0, 0.1, lim), -5.0, 1e-14);
  // ... and at least -v / dt (no speed below 0): 1/6 (-10) + 0 at 1 m/s.
  EXPECT_NEAR(LaggedAccel(-30.0, 0.0, 1.0, 0.1, lim), -10.0 / 6.0, 1e-14);
  lim.lag_s = -0.1;
  EXPECT_THROW(lim.Validate(), InvalidInput);
}

}  // namespace
}  // namespace accattack
