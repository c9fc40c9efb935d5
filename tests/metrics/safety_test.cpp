// Surrogate safety measures (issue 31): the pure definitions, the running tally and the
// tolerant reader of SUMO's SSM output, on hand-made numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "io/ssm_output.h"
#include "metrics/safety.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

Observation Obs(double s, double dv, bool leader = true) { return {s, dv, 20.0, leader}; }

TEST(Safety, TimeToCollisionIsGapOverClosingSpeedWhileClosing) {
  EXPECT_DOUBLE_EQ(TimeToCollision(Obs(20.0, -4.0), 50.0), 5.0);
  EXPECT_TRUE(std::isnan(TimeToCollision(Obs(20.0, 0.0), 50.0)));   // not closing
  EXPECT_TRUE(std::isnan(TimeToCollision(Obs(20.0, 1.0), 50.0)));   // opening
  EXPECT_TRUE(std::isnan(TimeToCollision(Obs(60.0, -4.0), 50.0)));  // beyond the range
  EXPECT_DOUBLE_EQ(TimeToCollision(Obs(50.0, -5.0), 50.0), 10.0);   // at the range: in
  EXPECT_TRUE(std::isnan(TimeToCollision(Obs(20.0, -4.0, false), 50.0)));  // no leader
  EXPECT_EQ(TimeToCollision(Obs(0.0, -4.0), 50.0), 0.0);   // contact (SUMO's computeTTC)
  EXPECT_EQ(TimeToCollision(Obs(-1.0, 2.0), 50.0), 0.0);  // overlapping, whatever dv
}

TEST(Safety, DracIsClosingSpeedSquaredOverTwiceTheGap) {
  EXPECT_DOUBLE_EQ(DecelerationToAvoidCrash(Obs(20.0, -4.0), 50.0), 16.0 / 40.0);
  EXPECT_EQ(DecelerationToAvoidCrash(Obs(20.0, 3.0), 50.0), 0.0);  // no braking needed
  EXPECT_TRUE(std::isnan(DecelerationToAvoidCrash(Obs(0.0, -4.0), 50.0)));  // collided
  EXPECT_TRUE(std::isnan(DecelerationToAvoidCrash(Obs(60.0, -4.0), 50.0)));
  // Braking at DRAC from the closing speed stops the closing exactly at contact.
  const double s = 12.0, dv = -6.0, drac = DecelerationToAvoidCrash(Obs(s, dv), 50.0);
  const double t = -dv / drac;
  EXPECT_NEAR(s + dv * t + 0.5 * drac * t * t, 0.0, 1e-12);
}

TEST(Safety, TallyCountsTimeBelowTheThresholdAndItsIntegral) {
  SafetyThresholds th;  // ttc 3 s
  SafetyTally tally;
  // TTC 5, 2, 1, opening, 2.5 at 0.1 s steps; perceived: the attack hides 10 m.
  const double s[] = {20.0, 8.0, 4.0, 10.0, 10.0};
  const double dv[] = {-4.0, -4.0, -4.0, 1.0, -4.0};
  for (int k = 0; k < 5; ++k) {
    const Observation truth = Obs(s[k], dv[k]);
    const Observation perceived = Obs(s[k] + 10.0, dv[k]);
    tally.Add(0.1 * k, truth, &perceived, th);
  }
  EXPECT_DOUBLE_EQ(tally.min_ttc_s, 1.0);
  EXPECT_DOUBLE_EQ(tally.min_ttc_time_s, 0.2);
  EXPECT_EQ(tally.samples_below_ttc, 3);
  EXPECT_NEAR(tally.tet_s, 0.3, 1e-12);
  EXPECT_NEAR(tally.tit_s2, 0.1 * (3 - 2) + 0.1 * (3 - 1) + 0.1 * (3 - 2.5), 1e-12);
  EXPECT_DOUBLE_EQ(tally.max_drac_mps2, 16.0 / 8.0);
  EXPECT_DOUBLE_EQ(tally.max_drac_time_s, 0.2);
  EXPECT_DOUBLE_EQ(tally.min_perceived_ttc_s, 14.0 / 4.0);  // never below 3 s
  EXPECT_EQ(tally.perceived_tet_s, 0.0);
}

TEST(Safety, TallyOfAVehicleThatNeverClosesHasNoTtc) {
  SafetyTally tally;
  for (int k = 0; k < 3; ++k) tally.Add(0.1 * k, Obs(30.0, 0.0), nullptr, SafetyThresholds{});
  EXPECT_TRUE(std::isnan(tally.min_ttc_s));
  EXPECT_TRUE(std::isnan(tally.min_perceived_ttc_s));
  EXPECT_EQ(tally.max_drac_mps2, 0.0);
  EXPECT_EQ(tally.tet_s, 0.0);
}

TEST(Safety, ThresholdsValidateNameTheField) {
  SafetyThresholds th;
  EXPECT_NO_THROW(th.Validate());
  th.range_m = -1.0;
  try {
    th.Validate();
    FAIL() << "range -1 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("range = -1"), std::string::npos) << e.what();
  }
}

TEST(SsmOutput, ReadsConflictsTolerantly) {
  testing::TempDir dir("ssm");
  testing::WriteText(dir / "ssm.xml", R"(<?xml version="1.0"?>
<SSMLog xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" future="1">
    <conflict begin="50.10" end="62.30" ego="v2" foe="v1">
        <minTTC time="59.50" position="1234.5,-1.6" type="2" value="0.42" speed="3.1"/>
        <maxDRAC time="59.40" position="1234.0,-1.6" type="2" value="10.73" speed="3.1"/>
        <PET time="NA" position="NA" type="NA" value="NA" speed="NA"/>
        <unknownElement/>
    </conflict>
    <conflict begin="70" end="71" ego="v2" foe="v3"/>
    <globalMeasures ego="v2"/>
</SSMLog>
)");
  const std::vector<SsmConflict> c = ReadSsmOutput(dir / "ssm.xml");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].ego, "v2");
  EXPECT_EQ(c[0].foe, "v1");
  EXPECT_DOUBLE_EQ(c[0].begin, 50.1);
  ASSERT_TRUE(c[0].min_ttc.has_value());
  EXPECT_DOUBLE_EQ(c[0].min_ttc->value, 0.42);
  EXPECT_DOUBLE_EQ(c[0].min_ttc->time, 59.5);
  EXPECT_EQ(c[0].min_ttc->type, 2);
  ASSERT_TRUE(c[0].max_drac.has_value());
  EXPECT_DOUBLE_EQ(c[0].max_drac->value, 10.73);
  EXPECT_FALSE(c[0].pet.has_value());  // NA
  EXPECT_FALSE(c[1].min_ttc.has_value());
  EXPECT_EQ(c[1].foe, "v3");
}

TEST(SsmOutput, RefusesWhatIsNoNumberWithFileAndLine) {
  testing::TempDir dir("ssm");
  testing::WriteText(dir / "ssm.xml", "<SSMLog>\n<conflict begin=\"1\" end=\"2\" ego=\"a\" foe=\"b\">\n"
                                      "<minTTC time=\"1.5\" value=\"x1\"/>\n</conflict>\n</SSMLog>\n");
  try {
    ReadSsmOutput(dir / "ssm.xml");
    FAIL() << "value=\"x1\" accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ssm.xml:3: <minTTC> value=\"x1\", expected a number or NA"),
              std::string::npos)
        << e.what();
  }
  testing::WriteText(dir / "ssm.xml", "<SSMLog>\n<conflict begin=\"1\" end=\"2\" ego=\"a\"/>\n</SSMLog>\n");
  EXPECT_THROW(ReadSsmOutput(dir / "ssm.xml"), InvalidInput);
  EXPECT_THROW(ReadSsmOutput(dir / "missing.xml"), InvalidInput);
}

}  // namespace
}  // namespace accattack
