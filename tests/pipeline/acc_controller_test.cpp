#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "attack/sensor_attack.h"
#include "model/acc_controller.h"
#include "pipeline/vehicle_pipeline.h"
#include "model/sumo_safe_speed.h"
#include "model/laws/expression_law.h"
#include "model/laws/ovrv_law.h"
#include "model/laws/sumo_cacc_law.h"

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

// Issue 28 item 13: in a run (facts given) the actuator never brakes beyond the vType's
// emergencyDecel, neither for a decelMax above it nor for the speedMax clamp of a vehicle
// above speedMax; an integrator's stage (no facts) is unchanged.
TEST(AccController, NoCommandBrakesBeyondTheVehiclesEmergencyDecel) {
  ActuatorLimits lim;
  lim.decel_max = 20.0;
  lim.speed_max = 20.0;
  const AccController c(std::make_shared<OvrvLaw>(OvrvParams{}), lim, 200.0);
  const Observation close{8.0, -10.0, 25.0, true};  // 25 m/s, 8 m behind a slower leader
  const Perception p = Perceive(c, close, {}, nullptr, false);
  VehicleFacts facts;
  facts.safe.emergency_decel = 9.0;
  const ControlStep free_run = Control(p, Decide(c, p), 0.1);
  EXPECT_DOUBLE_EQ(free_run.next_speed, 20.0) << "the speedMax clamp alone: -50 m/s^2";
  const ControlStep held = Control(p, Decide(c, p), 0.1, nullptr, 0.0, &facts);
  EXPECT_DOUBLE_EQ(held.next_speed, 25.0 - 0.9);
  EXPECT_NEAR(held.accel_applied, -9.0, 1e-12);
  const Perception mild = Perceive(c, {60.0, 0.0, 19.0, true}, {}, nullptr, false);
  EXPECT_EQ(Control(mild, Decide(c, mild), 0.1, nullptr, 0.0, &facts).next_speed,
            Control(mild, Decide(c, mild), 0.1).next_speed)
      << "unchanged where the floor does not bind";
}

// The safe-speed stage applies SUMO's CACC override (SumoCaccSpeedCap) only with sumoSemantics.
TEST(AccController, SafeSpeedStageAppliesTheLawsOwnCapOnlyWithSumoSemantics) {
  SumoCaccParams p;
  ActuatorLimits lim;
  lim.decel_max = 20.0;
  // 25 m/s, 37.5 m gap2pred to a leader at 18 m/s: gap closing, which brakes too late for
  // SUMO's override (v_safe + 2 about 23.7 m/s against the law's 24.7).
  const Observation closing{40.0, -7.0, 25.0, true};
  VehicleFacts facts;
  facts.safe.decel = 5.0;
  facts.safe.emergency_decel = 20.0;
  facts.safe.leader_decel = 5.0;
  SumoSafeSpeedParams safe;
  safe.decel = 5.0;
  safe.emergency_decel = 20.0;
  safe.leader_decel = 5.0;
  const double cap = SumoCaccSpeedCap(closing.s - p.min_gap, 25.0, 18.0, safe);
  ASSERT_GT(cap, 25.0 - 2.0) << "above the emergency floor, so the cap itself is seen";
  for (const bool on : {false, true}) {
    p.follow_speed_override = on;
    const AccController c(std::make_shared<SumoCaccLaw>(p), lim, 200.0);
    const Perception in = Perceive(c, closing, {}, nullptr, false, nullptr, {}, {true, 18.0, 0.0});
    SumoCaccLawState memory;
    memory.gap_control = true;
    const ControlStep st = Control(in, Decide(c, in), 0.1, &memory, 0.0, &facts);
    const double law_next = 25.0 + 0.1 * st.accel_law;
    ASSERT_LT(cap, law_next) << "the case has to make the override bind";
    EXPECT_EQ(st.safe_speed_capped, on);
    EXPECT_NEAR(st.next_speed, on ? cap : law_next, 1e-12);
  }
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

// Issue 28, item 2: a law's NaN used to be handed to the engine (SUMO then drove the vehicle
// with its own model). The actuator stage now never sees it: the step is flagged and holds the
// speed; the run session turns the flag into an error unless nonFiniteAccel="hold".
TEST(AccController, NonFiniteLawAccelerationIsFlaggedAndNeverReachesThePlant) {
  ExpressionLawParams lp;
  lp.accel = "0.02*(s-21.51-1.71*v) + 0.13*dv + 0.001*sqrt(s-20)";
  const AccController c(std::make_shared<ExpressionLaw>(lp), ActuatorLimits{}, 1000.0);
  EXPECT_EQ(c.nonfinite_accel(), NonFiniteAccel::kError);  // the default
  const SensorAttack case3 = Additive("-0.9*s", "-0.9*dv");
  // Perceived s = 0.1 * 57.12 = 5.712 m < 20 m: sqrt of a negative number.
  const ControlStep st = StepAccVehicle(c, 60.0, 0.1, {57.12, 0.0, 21.0, true}, &case3);
  EXPECT_TRUE(st.nonfinite_accel);
  EXPECT_TRUE(std::isnan(st.accel_law));
  EXPECT_EQ(st.accel_applied, 0.0);
  EXPECT_EQ(st.next_speed, 21.0);
  EXPECT_FALSE(st.nonfinite_perceived);  // the perceived values themselves were finite
  const std::string msg = NonFiniteAccelError(60.0, "v2", c.law(), st, st.perceived, 0.25);
  EXPECT_EQ(msg.rfind("t = 60 s: vehicle 'v2': its expression law returned the acceleration nan "
                      "from s = 5.71",
                      0),
            0u)
      << msg;
  EXPECT_NE(msg.find(" m, dv = 0 m/s, v = 21 m/s, own acceleration 0.25 m/s^2 (under attack; "
                     "true s = 57.12 m, dv = 0 m/s); a non-finite acceleration is an error"),
            std::string::npos)
      << msg;
  // Without the attack the same law is finite there: nothing is flagged, nothing changes.
  const ControlStep clean = StepAccVehicle(c, 60.0, 0.1, {57.12, 0.0, 21.0, true}, nullptr);
  EXPECT_FALSE(clean.nonfinite_accel);
  EXPECT_EQ(clean.accel_applied, clean.accel_law);
  EXPECT_EQ(clean.next_speed, 21.0 + 0.1 * clean.accel_law);
  // +inf is non-finite too; a cooperative law's message names its beacon.
  lp.accel = "1/(vl-v)";
  const AccController coop(std::make_shared<ExpressionLaw>(lp), ActuatorLimits{}, 1000.0);
  ControlStep inf = StepAccVehicle(coop, 60.0, 0.1, {57.12, 0.0, 21.0, true}, nullptr);
  EXPECT_TRUE(inf.nonfinite_accel);
  EXPECT_EQ(inf.accel_applied, 0.0);
  EXPECT_NE(NonFiniteAccelError(1.0, "p4", coop.law(), inf, inf.perceived, 0.0).find(", no beacon"),
            std::string::npos);
}

TEST(AccController, LeaderBeyondSensorRangeMeansCruiseControl) {
  const AccController c(std::make_shared<OvrvLaw>(OvrvParams{}), ActuatorLimits{}, 100.0);
  const ControlStep st = StepAccVehicle(c, 10.0, 0.1, {150.0, 0.0, 21.0, true}, nullptr);
  EXPECT_FALSE(st.truth.has_leader);
  EXPECT_DOUBLE_EQ(st.accel_law, 0.4 * (30.0 - 21.0));
}


// actuatorLag in the actuator stage of a vehicle's step (facts and dt > 0): the law's command
// lagged with the realised acceleration of the last step, alpha = 0.1 / 0.6; an integrator's
// stage (dt = 0) and a controller without a lag get the saturated command.
TEST(AccController, ActuatorLagLagsTheCommandInARunOnly) {
  ActuatorLimits lim;
  lim.accel_max = 3.0;
  lim.decel_max = 9.0;
  lim.lag_s = 0.5;
  const AccController c(std::make_shared<OvrvLaw>(OvrvParams{}), lim, 200.0);
  const Observation free{0.0, 0.0, 20.0, false};  // OVRV's cruise: 0.4 (30 - 20) = 4 -> 3
  const Perception p = Perceive(c, free, {}, nullptr, false);
  const VehicleFacts facts;
  const ControlStep step = Control(p, Decide(c, p), 0.1, nullptr, -3.0, &facts);
  EXPECT_NEAR(step.accel_law, 4.0, 1e-12);
  EXPECT_NEAR(step.accel_applied, 3.0 / 6.0 - 3.0 * 5.0 / 6.0, 1e-12);  // -2
  EXPECT_NEAR(step.next_speed, 20.0 - 0.2, 1e-12);
  EXPECT_NEAR(Control(p, Decide(c, p), 0.0, nullptr, -3.0, &facts).accel_applied, 3.0, 1e-12);
  const ControlStep plain = Control(p, Decide(Paper(), p), 0.1, nullptr, -3.0, &facts);
  EXPECT_NEAR(plain.accel_applied, 1.4, 1e-12);  // the paper's accelMax, no lag
}

}  // namespace
}  // namespace accattack
