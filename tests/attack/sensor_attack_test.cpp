#include <gtest/gtest.h>

#include "attack/sensor_attack.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::MakeAttack;


TEST(SensorAttack, AdditiveIsEquation31) {
  const auto a = MakeAttack(AttackType::kAdditive, "-0.9*s", "-0.9*dv", {}, {50.0, 80.0});
  const Observation p = a.Falsify(60.0, {50.0, 2.0, 20.0, true});
  EXPECT_DOUBLE_EQ(p.s, 50.0 - 45.0);
  EXPECT_DOUBLE_EQ(p.dv, 2.0 - 1.8);
  EXPECT_DOUBLE_EQ(p.v, 20.0);  // own speed is never falsified
}

TEST(SensorAttack, MultiplicativeIsEquation320) {
  const auto a = MakeAttack(AttackType::kMultiplicative, "1/s + 0.5", "2", {}, {50.0, 80.0});
  const Observation p = a.Falsify(60.0, {40.0, -1.0, 20.0, true});
  EXPECT_DOUBLE_EQ(p.s, 40.0 * (1.0 / 40.0 + 0.5));
  EXPECT_DOUBLE_EQ(p.dv, -2.0);
}

TEST(SensorAttack, OmittedFunctionLeavesMeasurementAlone) {
  const auto a = MakeAttack(AttackType::kAdditive, "-0.5*s", "", {}, {50.0, 80.0});
  const Observation p = a.Falsify(60.0, {40.0, -1.0, 20.0, true});
  EXPECT_DOUBLE_EQ(p.s, 20.0);
  EXPECT_DOUBLE_EQ(p.dv, -1.0);
  const auto m = MakeAttack(AttackType::kMultiplicative, "", "0.5", {}, {50.0, 80.0});
  EXPECT_DOUBLE_EQ(m.Falsify(60.0, {40.0, -1.0, 20.0, true}).s, 40.0);
}

TEST(SensorAttack, WindowIsHalfOpen) {
  const auto a = MakeAttack(AttackType::kAdditive, "-0.9*s", "", {}, {50.0, 80.0});
  const Observation truth{50.0, 0.0, 20.0, true};
  EXPECT_DOUBLE_EQ(a.Falsify(49.999, truth).s, 50.0);
  EXPECT_DOUBLE_EQ(a.Falsify(50.0, truth).s, 5.0);
  EXPECT_DOUBLE_EQ(a.Falsify(79.999, truth).s, 5.0);
  EXPECT_DOUBLE_EQ(a.Falsify(80.0, truth).s, 50.0);
}

TEST(SensorAttack, NothingToFalsifyWithoutLeader) {
  const auto a = MakeAttack(AttackType::kAdditive, "s + 100", "", {}, {50.0, 80.0});
  const Observation p = a.Falsify(60.0, {0.0, 0.0, 20.0, false});
  EXPECT_FALSE(p.has_leader);
  EXPECT_DOUBLE_EQ(p.s, 0.0);
}

}  // namespace
}  // namespace accattack
