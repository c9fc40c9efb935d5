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

}  // namespace
}  // namespace accattack
