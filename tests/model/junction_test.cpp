#include <gtest/gtest.h>

#include <cmath>

#include "model/junction.h"

namespace accattack {
namespace {

// A vehicle commanded StopSpeed every step, then braking at b (semi-implicit Euler, SUMO's
// update), stops before the line.
TEST(Junction, StopSpeedStopsWithinTheGap) {
  const double dt = 0.1, b = 4.5;
  for (double gap : {0.5, 3.0, 20.0, 80.0, 300.0}) {
    double v = StopSpeed(gap, b, dt);
    double x = v * dt;
    while (v > 0.0) {
      v = std::max(0.0, v - b * dt);
      x += v * dt;
    }
    EXPECT_LE(x, gap + 1e-9) << gap;
    if (gap >= 3.0) {
      EXPECT_GT(x, 0.8 * gap) << gap;  // not needlessly early
    }
  }
  EXPECT_EQ(StopSpeed(0.0, b, dt), 0.0);
  EXPECT_EQ(StopSpeed(-1.0, b, dt), 0.0);
}

TEST(Junction, GreenOrNoSignalLeavesTheCommand) {
  const JunctionLimits lim{4.5, 9.0};
  EXPECT_EQ(JunctionSpeed(14.0, 13.9, NextSignal{}, lim, 0.1), 14.0);
  EXPECT_EQ(JunctionSpeed(14.0, 13.9, NextSignal{true, 5.0, 'G'}, lim, 0.1), 14.0);
  EXPECT_EQ(JunctionSpeed(14.0, 13.9, NextSignal{true, 5.0, 'g'}, lim, 0.1), 14.0);
}

TEST(Junction, RedFarAheadLeavesTheCommandAndNearCapsIt) {
  const JunctionLimits lim{4.5, 9.0};
  EXPECT_EQ(JunctionSpeed(14.0, 13.9, NextSignal{true, 200.0, 'r'}, lim, 0.1), 14.0);
  const double capped = JunctionSpeed(14.0, 13.9, NextSignal{true, 20.0, 'r'}, lim, 0.1);
  EXPECT_LT(capped, 13.9);
  EXPECT_GE(capped, 13.9 - 9.0 * 0.1 - 1e-12);  // never harder than emergencyDecel
}

TEST(Junction, NeverBrakesHarderThanEmergencyDecel) {
  const JunctionLimits lim{4.5, 9.0};
  // 1 m before a red line at 20 m/s: cannot stop; the stage brakes at emergencyDecel.
  EXPECT_DOUBLE_EQ(JunctionSpeed(20.0, 20.0, NextSignal{true, 1.0, 'r'}, lim, 0.1), 19.1);
  // The same on yellow is driven through, as SUMO's drivers do.
  EXPECT_EQ(JunctionSpeed(20.0, 20.0, NextSignal{true, 1.0, 'y'}, lim, 0.1), 20.0);
  // A yellow that can still be stopped for at decel is stopped for; 1 m closer it is not.
  EXPECT_LT(JunctionSpeed(14.0, 13.9, NextSignal{true, 23.0, 'y'}, lim, 0.1), 13.9);
  EXPECT_EQ(JunctionSpeed(14.0, 13.9, NextSignal{true, 22.0, 'y'}, lim, 0.1), 14.0);
}

}  // namespace
}  // namespace accattack
