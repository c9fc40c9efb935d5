#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "attack/sensor_attack.h"
#include "model/acc_controller.h"
#include "pipeline/vehicle_pipeline.h"

namespace accattack {
namespace {

AccController Paper() {
  return AccController(std::make_shared<OvrvLaw>(OvrvParams{}), ActuatorLimits{}, 200.0);
}

SensorAttack Additive(const char* g1, const char* g2) {
  return SensorAttack("a", AttackType::kAdditive, Expression::Compile(g1, "s"),
                      Expression::Compile(g2, "dv"), {50.0, 80.0}, {"v2"});
}

TEST(AccController, ZeroAttackReproducesBaselineBitForBit) {
  const AccController c = Paper();
  const SensorAttack zero = Additive("0*s", "0*dv");
  for (double s : {30.0, 57.42, 90.0}) {
    for (double dv : {-3.0, 0.0, 2.0}) {
      const Observation obs{s, dv, 21.0, true};
      const ControlStep a = StepAccVehicle(c, 60.0, 0.1, obs, &zero);
      const ControlStep b = StepAccVehicle(c, 60.0, 0.1, obs, nullptr);
      EXPECT_TRUE(a.attack_active);
      EXPECT_EQ(a.accel_law, b.accel_law);
      EXPECT_EQ(a.next_speed, b.next_speed);
    }
  }
}

TEST(AccController, AttackFeedsFalsifiedObservationToLaw) {
  const AccController c = Paper();
  const SensorAttack a = Additive("-0.9*s", "-0.9*dv");
  const ControlStep st = StepAccVehicle(c, 60.0, 0.1, {57.42, 1.0, 21.0, true}, &a);
  EXPECT_NEAR(st.perceived.s, 5.742, 1e-12);
  EXPECT_NEAR(st.accel_law, 0.02 * (5.742 - 57.42) + 0.13 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(st.accel_applied, st.accel_law);  // -1.02 is within [-2.5, 1.4]
  EXPECT_DOUBLE_EQ(st.next_speed, 21.0 + st.accel_applied * 0.1);
}

TEST(AccController, ActuatorStageSaturates) {
  const AccController c = Paper();
  const SensorAttack a = Additive("10*s", "-5*dv");
  const ControlStep st = StepAccVehicle(c, 60.0, 0.1, {57.42, 0.0, 21.0, true}, &a);
  // perceived s = 57.42 + 10 * 57.42 = 631.62, dv = 0: a = k1 (631.62 - eta - tau v) =
  // 0.02 * (631.62 - 21.51 - 1.71 * 21) = 0.02 * 574.2 = 11.484 (seed eq. 3.6), above 1.4.
  EXPECT_NEAR(st.accel_law, 11.484, 1e-12);
  EXPECT_DOUBLE_EQ(st.accel_applied, 1.4);
  EXPECT_DOUBLE_EQ(st.next_speed, 21.14);
}

TEST(AccController, NonFinitePerceivedValueNeverReachesThePlant) {
  const AccController c = Paper();
  const SensorAttack a = Additive("1/(s-57.42)", "0*dv");
  const ControlStep st = StepAccVehicle(c, 60.0, 0.1, {57.42, 0.0, 21.0, true}, &a);
  EXPECT_TRUE(st.nonfinite_perceived);
  EXPECT_DOUBLE_EQ(st.perceived.s, 57.42);
  EXPECT_TRUE(std::isfinite(st.next_speed));
  EXPECT_NEAR(st.accel_law, 0.0, 1e-12);
}

TEST(AccController, LeaderBeyondSensorRangeMeansCruiseControl) {
  const AccController c(std::make_shared<OvrvLaw>(OvrvParams{}), ActuatorLimits{}, 100.0);
  const ControlStep st = StepAccVehicle(c, 10.0, 0.1, {150.0, 0.0, 21.0, true}, nullptr);
  EXPECT_FALSE(st.truth.has_leader);
  EXPECT_DOUBLE_EQ(st.accel_law, 0.4 * (30.0 - 21.0));
}

}  // namespace
}  // namespace accattack
