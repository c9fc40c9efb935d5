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

// The envelope (Ahn et al. 2002, ORNL data): 0-110 ft/s, -5 to +12 ft/s^2.
TEST(VtMicroEnvelope, BoundsAreTheOrnlDataRange) {
  const FuelEnvelope env;
  EXPECT_NEAR(env.speed_max_mps * 3.6, 120.7, 0.05);
  EXPECT_NEAR(env.accel_min_mps2, -1.524, 1e-9);
  EXPECT_NEAR(env.accel_max_mps2, 3.6576, 1e-9);
  EXPECT_FALSE(env.Outside(21.0, -1.0));
  EXPECT_TRUE(env.Outside(21.0, -2.0));
  EXPECT_TRUE(env.Outside(40.0, 0.0));
  EXPECT_TRUE(env.Outside(-0.1, 0.0));
  EXPECT_TRUE(env.Outside(21.0, NAN));
}

// Finite, positive and bounded for every v in [0, 60] m/s and a in [-15, 15] m/s^2: the
// polynomial itself reaches 2e21 mL/s at 20 m/s and -9 m/s^2 (shared/VT-MICRO.md).
TEST(VtMicroEnvelope, RateIsFinitePositiveAndBoundedEverywhere) {
  double largest = 0.0;
  for (int i = 0; i <= 600; ++i) {
    for (int j = -1500; j <= 1500; j += 5) {
      const double v = 0.1 * i, a = 0.01 * j;
      const double r = VtMicroFuelRate(v, a);
      ASSERT_TRUE(std::isfinite(r)) << v << " " << a;
      ASSERT_GT(r, 0.0) << v << " " << a;
      largest = std::max(largest, r);
    }
  }
  // Inside the envelope the largest rate is about 0.06 L/s (full throttle); nothing above.
  EXPECT_LT(largest, 0.1);
  EXPECT_GT(VtMicroFuelRatePolynomial(20.0, -9.0), 1e15);  // what the clamp prevents
  EXPECT_DOUBLE_EQ(VtMicroFuelRate(20.0, -9.0), VtMicroFuelRate(20.0, -1.524));
  EXPECT_DOUBLE_EQ(VtMicroFuelRate(60.0, 0.0), VtMicroFuelRate(110 * 0.3048, 0.0));
  EXPECT_DOUBLE_EQ(VtMicroFuelRate(21.0, NAN), VtMicroFuelRate(21.0, 0.0));
}

// Harder braking never costs more fuel below the envelope (the clamp holds the rate), and
// inside it the published M polynomial falls with the deceleration down to about -1.2 m/s^2,
// where it has its minimum (it rises again by up to 8 % to the edge at -1.524 m/s^2 at
// motorway speed: a property of the coefficients). At v < 0.7 m/s its slope in a is negative
// near a = 0 (u-slope -0.018 at v = 0), a regime without braking of any consequence.
TEST(VtMicroEnvelope, MonotoneInDecelerationDownToTheEnvelope) {
  for (int i = 7; i <= 600; ++i) {
    const double v = 0.1 * i;
    double previous = VtMicroFuelRate(v, -1e-3);
    for (int j = -2; j >= -110; --j) {  // -0.02 .. -1.10 m/s^2
      const double r = VtMicroFuelRate(v, 0.01 * j);
      ASSERT_LE(r, previous * (1 + 1e-12)) << "v=" << v << " a=" << 0.01 * j;
      previous = r;
    }
    const double edge = VtMicroFuelRate(v, -1.524);
    for (double a = -1.6; a >= -15.0; a -= 0.1) {
      ASSERT_DOUBLE_EQ(VtMicroFuelRate(v, a), edge) << "v=" << v << " a=" << a;
    }
  }
}

TEST(VtMicroEnvelope, ValidateNamesTheField) {
  FuelEnvelope env;
  env.accel_min_mps2 = 0.5;
  try {
    env.Validate();
    FAIL() << "accepted accelMin 0.5";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("accelMin=0.5"), std::string::npos) << e.what();
  }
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
