#include <gtest/gtest.h>

#include <cmath>

#include "metrics/metrics.h"
#include "util/error.h"

namespace accattack {
namespace {

// shared/VT-MICRO.md sanity values [mL/s].
TEST(VtMicro, SanityValues) {
  EXPECT_NEAR(VtMicroFuelRate(0.0, 0.0) * 1e3, 0.437, 0.0005);
  EXPECT_NEAR(VtMicroFuelRate(21.0, 0.0) * 1e3, 1.627, 0.0005);
  EXPECT_NEAR(VtMicroFuelRate(100.0 / 3.6, 0.0) * 1e3, 2.30, 0.005);
  EXPECT_NEAR(VtMicroFuelRate(21.0, 1.0) * 1e3, 6.30, 0.005);
  EXPECT_NEAR(VtMicroFuelRate(21.0, -1.0) * 1e3, 0.72, 0.005);
}

TEST(VtMicro, UsesMatrixMForDeceleration) {
  // Just below zero the M matrix gives 1.654 mL/s at 21 m/s (the model's jump at u = 0).
  EXPECT_NEAR(VtMicroFuelRate(21.0, -1e-5) * 1e3, 1.654, 0.0005);
  // Round-off-sized accelerations count as cruising.
  EXPECT_DOUBLE_EQ(VtMicroFuelRate(21.0, -1e-13), VtMicroFuelRate(21.0, 0.0));
}

TEST(Fuel, ConstantCruiseIsRateTimesDuration) {
  VehicleSeries s;
  for (int k = 0; k <= 100; ++k) s.Append(k * 0.1, 21.0, 0.0);
  EXPECT_NEAR(FuelLitres(s), VtMicroFuelRate(21.0, 0.0) * 10.0, 1e-12);
}

Trajectory TwoVehicles() {
  Trajectory t;
  for (int k = 0; k <= 40; ++k) {
    const double time = k * 0.5;  // 0 .. 20 s
    t.vehicles["a"].Append(time, 21.0, 0.0);
    t.vehicles["b"].Append(time, time < 10.0 ? 21.0 : 18.0, 0.0);
  }
  return t;
}

TEST(Asv, HandMadeTrajectory) {
  const Trajectory t = TwoVehicles();
  // a: 0; b: |18 - 21| = 3 on [10, 20] plus the trapezoid over the jump [9.5, 10]:
  // 0.5 * (0 + 3) * 0.5 = 0.75, so the integral over [5, 20] is 30.75.
  EXPECT_NEAR(AverageSpeedVariation(t, {"a", "b"}, 5.0, 20.0, 21.0), 30.75 / (2 * 15.0), 1e-12);
  EXPECT_NEAR(AverageSpeedVariation(t, {"a"}, 0.0, 20.0, 21.0), 0.0, 1e-15);
  EXPECT_NEAR(AverageSpeedVariation(t, {"a"}, 0.0, 20.0, 20.0), 1.0, 1e-12);
}

TEST(Asv, RejectsBadWindowsAndUnknownVehicles) {
  const Trajectory t = TwoVehicles();
  EXPECT_THROW(AverageSpeedVariation(t, {"a"}, 10.0, 10.0, 21.0), InvalidInput);
  EXPECT_THROW(AverageSpeedVariation(t, {"zz"}, 0.0, 10.0, 21.0), InvalidInput);
  EXPECT_THROW(AverageSpeedVariation(t, {"a"}, 30.0, 40.0, 21.0), InvalidInput);
  EXPECT_THROW(AverageSpeedVariation(t, {"a"}, 10.0, 25.0, 21.0), InvalidInput);  // ends early
}

TEST(MinSpeed, IsTheSmallestSample) {
  const Trajectory t = TwoVehicles();
  EXPECT_DOUBLE_EQ(MinSpeed(t.vehicles.at("b")), 18.0);
}

}  // namespace
}  // namespace accattack
