// The plausibility detector (issue 32: F2MD's beacon checks) on constructed beacon streams:
// an honest sender passes every check, each fault fails the check it should (and only it), the
// statistic counts failures over the sliding window, a silence counts once, a new radar track
// starts afresh, and the thresholds are validated with the parameter named.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "channel/beacon.h"
#include "channel/v2v_channel.h"
#include "detect/detection.h"
#include "detect/detector.h"
#include "util/error.h"

namespace accattack {
namespace {

constexpr double kDt = 0.1;

DetectorSpec Plausibility(double threshold = 0.0) {
  DetectorSpec d;
  d.id = "p";
  d.where = "e.xml:9";
  d.type = DetectorType::kPlausibility;
  d.threshold = threshold;
  return d;
}

// A sender that brakes at 2 m/s^2 from 25 m/s, beaconing every step with no latency: beacon k
// carries v_k, the realised acceleration over the step ending at k and its front bumper, moved
// as SUMO moves it (x_k = x_{k-1} + v_k dt) along x (as the channel's).
constexpr double kBrake = -2.0;
double SpeedAt(long k) { return 25.0 + kBrake * static_cast<double>(k) * kDt; }
double XAt(long k) {
  double x = 100.0;
  for (long j = 1; j <= k; ++j) x += SpeedAt(j) * kDt;
  return x;
}
Beacon Honest(long k) {
  return {k, static_cast<double>(k) * kDt, SpeedAt(k), kBrake, {XAt(k), 0.0}};
}
// The receiver 20 m behind the sender's back (length 5 m), its radar saying so.
constexpr double kSpacing = 20.0;
PlanePoint ReceiverAt(long k) { return {XAt(k) - kSpacing - 5.0, 0.0}; }
DetectorInput At(long k, const ReceivedBeacons* rx, bool has_leader = true) {
  DetectorInput in;
  in.k = k;
  in.t = static_cast<double>(k) * kDt;
  in.dt = kDt;
  in.has_leader = has_leader;
  in.s = kSpacing;
  in.beacons = rx;
  return in;
}

struct Feed {
  std::unique_ptr<Detector> det;
  ReceivedBeacons rx;
  double spacing_error = 0.0;  // added to the radar's spacing
  explicit Feed(DetectorSpec d = Plausibility()) : det(d.Make()) {}
  double Step(long k, std::vector<Beacon> arrived, bool has_leader = true, bool new_track = false) {
    rx.arrived = std::move(arrived);
    rx.receiver_pos = ReceiverAt(k);
    DetectorInput in = At(k, &rx, has_leader);
    in.s += spacing_error;
    in.new_track = new_track;
    return det->Update(in);
  }
  long Failed(PlausibilityCheck c) const { return (*det->FailedChecks())[static_cast<size_t>(c)]; }
};

TEST(Plausibility, AnHonestBrakingSenderPassesEveryCheck) {
  Feed f;
  for (long k = 0; k < 100; ++k) EXPECT_EQ(f.Step(k, {Honest(k)}), 0.0) << k;
  // Every other beacon lost (0.2 s apart): the speed change still matches the acceleration.
  Feed g;
  for (long k = 0; k < 100; ++k) EXPECT_EQ(g.Step(k, k % 2 == 0 ? std::vector<Beacon>{Honest(k)} : std::vector<Beacon>{}), 0.0);
}

TEST(Plausibility, EachFaultFailsItsCheck) {
  const auto fault = [](long at, auto change) {
    Feed f;
    CheckFailures at_fault{};
    for (long k = 0; k < 30; ++k) {
      Beacon b = Honest(k);
      if (k == at) change(b);
      f.Step(k, {b});
      if (k == at) at_fault = *f.det->FailedChecks();
    }
    return at_fault;
  };
  using C = PlausibilityCheck;
  const auto only = [](const CheckFailures& n, C c, long count) {
    for (size_t i = 0; i < kPlausibilityChecks; ++i) {
      EXPECT_EQ(n[i], i == static_cast<size_t>(c) ? count : 0) << ToString(static_cast<C>(i));
    }
  };
  // Speed beyond maxSpeed (70 + 1 m/s): also a jump the acceleration does not explain.
  CheckFailures n = fault(10, [](Beacon& b) { b.leader_speed_mps = 72.0; });
  EXPECT_EQ(n[static_cast<size_t>(C::kSpeed)], 1);
  EXPECT_EQ(n[static_cast<size_t>(C::kSpeedChange)], 1);
  // Negative speed, from a sender standing still: -0.99 m/s is within the 1 m/s tolerance,
  // -1.01 is not.
  {
    Feed f;
    f.Step(0, {{0, 0.0, 0.0, 0.0, {}}});
    f.Step(1, {{1, 0.1, -0.99, 0.0, {}}});
    EXPECT_EQ(f.Failed(C::kSpeed), 0);
    f.Step(2, {{2, 0.2, -1.01, 0.0, {}}});
    EXPECT_EQ(f.Failed(C::kSpeed), 1);
  }
  // Acceleration beyond maxAccel 5 / maxDecel 10 (the speed change lies within the tolerance
  // of the range of the two accelerations).
  only(fault(10, [](Beacon& b) { b.leader_accel_mps2 = -10.5; }), C::kAccel, 1);
  only(fault(10, [](Beacon& b) { b.leader_accel_mps2 = 5.5; }), C::kAccel, 1);
  // A speed step of 1.5 m/s in 0.1 s with the reported -2 m/s^2: only the speed change.
  only(fault(10, [](Beacon& b) { b.leader_speed_mps += 1.5; }), C::kSpeedChange, 1);
  // Within the tolerance: 0.9 m/s.
  only(fault(10, [](Beacon& b) { b.leader_speed_mps += 0.9; }), C::kSpeedChange, 0);
  // Stale: every beacon arrives 0.6 s after it was sent (maxAge 0.3 s), still 0.1 s apart.
  {
    Feed f;
    for (long k = 0; k < 10; ++k) {
      Beacon b = Honest(k);
      b.sent_s -= 0.6;  // every beacon 0.6 s old
      f.Step(k, {b});
      EXPECT_EQ(f.Failed(C::kAge), 1) << k;
      EXPECT_EQ(f.Failed(C::kFrequency), 0) << k;
    }
  }
  // Too frequent: two beacons 0.01 s apart (minInterval 0.05 s), or one sent again.
  {
    Feed f;
    f.Step(0, {Honest(0)});
    Beacon again = Honest(0);
    again.sent_s += 0.01;
    f.Step(1, {again});
    EXPECT_EQ(f.Failed(C::kFrequency), 1);
    f.Step(2, {Honest(0)});  // out of order
    EXPECT_EQ(f.Failed(C::kFrequency), 1);
  }
}

TEST(Plausibility, ASilenceCountsOnceAndANewTrackStartsAfresh) {
  Feed f;
  for (long k = 0; k < 10; ++k) f.Step(k, {Honest(k)});
  // Beacons stop after k = 9 (t = 0.9 s): the gap exceeds maxInterval 1 s at t = 2.0 s.
  long failures = 0;
  double first = NAN;
  for (long k = 10; k < 60; ++k) {
    f.Step(k, {});
    failures += f.Failed(PlausibilityCheck::kFrequency);
    if (f.Failed(PlausibilityCheck::kFrequency) && std::isnan(first)) first = static_cast<double>(k) * kDt;
  }
  EXPECT_EQ(failures, 1);
  EXPECT_NEAR(first, 2.0, 1e-9);
  // The beacons resume 5 s later: the speed change over 5 s is more than maxInterval apart,
  // so not compared; no failure.
  f.Step(60, {Honest(60)});
  EXPECT_EQ(f.Failed(PlausibilityCheck::kSpeedChange), 0);
  EXPECT_EQ(f.Failed(PlausibilityCheck::kFrequency), 0);
  // No radar leader: a sender that left is no gap.
  Feed g;
  for (long k = 0; k < 10; ++k) g.Step(k, {Honest(k)});
  long gaps = 0;
  for (long k = 10; k < 60; ++k) gaps += (g.Step(k, {}, /*has_leader=*/false) > 0.0);
  EXPECT_EQ(gaps, 0);
  // A new track (another leader): its first beacon is not compared with the old sender's.
  Feed h;
  for (long k = 0; k < 10; ++k) h.Step(k, {Honest(k)});
  Beacon other{10, 1.0, 12.0, 0.0, {XAt(10), 0.0}};
  h.Step(10, {other}, true, /*new_track=*/true);
  EXPECT_EQ(h.Failed(PlausibilityCheck::kSpeedChange), 0);
  Feed same;  // the same beacon on the same track: a 10 m/s jump
  for (long k = 0; k < 10; ++k) same.Step(k, {Honest(k)});
  same.Step(10, {other});
  EXPECT_EQ(same.Failed(PlausibilityCheck::kSpeedChange), 1);
}

TEST(Plausibility, PositionRangeAndSuddenAppearance) {
  using C = PlausibilityCheck;
  // A position 3 m ahead of and 5 m beside the sender's track at one beacon: it moved 7.3 m
  // where its speeds say 2.3 m (and 5 m back at the next), and it claims 28.4 m from the
  // receiver where the radar's spacing + length say 25 m. (The checks compare
  // distances: a jump back along the road by twice the distance travelled would pass the
  // position check; the range check sees it.)
  {
    Feed f;
    for (long k = 0; k < 30; ++k) {
      Beacon b = Honest(k);
      if (k == 10) b.pos = {b.pos.x + 3.0, 5.0};
      f.Step(k, {b});
      EXPECT_EQ(f.Failed(C::kPosition), k == 10 || k == 11 ? 1 : 0) << k;
      EXPECT_EQ(f.Failed(C::kRange), k == 10 ? 1 : 0) << k;
    }
  }
  // The radar says 2.5 m more than the beacons (rangeTolerance 2 m): range only; 1.5 m: none.
  for (const double error : {2.5, 1.5}) {
    Feed f;
    f.spacing_error = error;
    long range = 0, others = 0;
    for (long k = 0; k < 30; ++k) {
      f.Step(k, {Honest(k)});
      range += f.Failed(C::kRange);
      for (size_t c = 0; c < kPlausibilityChecks; ++c) others += (*f.det->FailedChecks())[c];
    }
    EXPECT_EQ(range, error > 2.0 ? 30 : 0) << error;
    EXPECT_EQ(others, range) << error;
  }
  // A track seen by the radar for 2 s with no beacon, then a sender 25 m ahead: a sudden
  // appearance (appearanceRange 100 m); heard at 0.5 s it is not; appearanceRange 0: never.
  const auto appearing = [](long first_k, double range_m) {
    DetectorSpec d = Plausibility();
    d.plausibility.appearance_range_m = range_m;
    Feed f(d);
    long n = 0;
    for (long k = 0; k < 40; ++k) {
      f.Step(k, k >= first_k ? std::vector<Beacon>{Honest(k)} : std::vector<Beacon>{});
      n += f.Failed(C::kAppearance);
    }
    return n;
  };
  EXPECT_EQ(appearing(20, 100.0), 1);
  EXPECT_EQ(appearing(20, 20.0), 0);  // 25 m front to front: beyond 20 m
  EXPECT_EQ(appearing(5, 100.0), 0);
  EXPECT_EQ(appearing(20, 0.0), 0);
}

TEST(Plausibility, StatisticCountsFailuresOverTheWindow) {
  Feed f;  // window 1 s = 10 steps
  std::vector<double> stat;
  for (long k = 0; k < 40; ++k) {
    Beacon b = Honest(k);
    if (k == 10 || k == 14) b.leader_accel_mps2 = -12.0;  // accel fails; so does speed change
    stat.push_back(f.Step(k, {b}));
  }
  // Only the accel check fails, at 10 and 14: the speed change, -0.2 m/s, lies in
  // [min(a1, a2) dt - 1, max(a1, a2) dt + 1] = [-2.2, 0.8] m/s.
  EXPECT_EQ(stat[9], 0.0);
  EXPECT_EQ(stat[10], 1.0);
  EXPECT_EQ(stat[14], 2.0);
  EXPECT_EQ(stat[19], 2.0);
  EXPECT_EQ(stat[20], 1.0);  // k = 10 left the window of steps 11..20
  EXPECT_EQ(stat[24], 0.0);
}

TEST(Plausibility, SummaryCountsChecksByAttackState) {
  DetectionMonitor mon({Plausibility()}, 1);
  DetectorBank bank = mon.NewBank("v");
  bank.link.assign(1, 0);  // it reads link 0 of `links`
  std::vector<ReceivedBeacons> links(1);
  for (long k = 0; k < 30; ++k) {
    Beacon b = Honest(k);
    if (k == 5 || k == 20) b.leader_speed_mps = 80.0;
    links[0].arrived = {b};
    links[0].receiver_pos = ReceiverAt(k);
    DetectorInput in = At(k, nullptr);
    in.attack_active = k >= 15;
    mon.Update(bank, in, &links);
  }
  const auto j = mon.ToJson()["p"];
  EXPECT_EQ(j["type"], "plausibility");
  EXPECT_EQ(j["checks_failed"]["speed"], 1);
  EXPECT_EQ(j["checks_failed_attacked"]["speed"], 1);
  EXPECT_EQ(j["checks_failed"]["speedChange"], 2);  // into 80 m/s and back out
  EXPECT_EQ(j["checks_failed_attacked"]["speedChange"], 2);
  EXPECT_EQ(j["checks_failed"]["position"], 2);  // 80 m/s would have moved it 5 m in 0.1 s
  EXPECT_EQ(j["checks_failed"]["range"], 0);
  EXPECT_EQ(j["alarms"], 2);
  EXPECT_EQ(j["false_alarms"], 1);
}

TEST(Plausibility, ThresholdsAreValidatedWithTheParameterNamed) {
  const auto refused = [](DetectorSpec d, const std::string& what) {
    try {
      d.Validate();
      ADD_FAILURE() << "accepted; expected " << what;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("e.xml:9: detector 'p' ", 0), 0u) << e.what();
    }
  };
  Plausibility().Validate();
  DetectorSpec d = Plausibility();
  d.plausibility.max_speed_mps = 0.0;
  refused(d, "maxSpeed=0, expected a finite number > 0 and <= 100 [m/s]");
  d = Plausibility();
  d.plausibility.max_decel_mps2 = 25.0;
  refused(d, "maxDecel=25");
  d = Plausibility();
  d.plausibility.speed_tol_mps = -1.0;
  refused(d, "speedTolerance=-1");
  d = Plausibility();
  d.plausibility.window_s = NAN;
  refused(d, "window=nan");
  d = Plausibility();
  d.plausibility.min_interval_s = 0.5;
  d.plausibility.max_interval_s = 0.4;
  refused(d, "minInterval=0.5 s is not below maxInterval=0.4 s");
  // An observer link (a vehicle whose law reads no beacons) every 2 s against maxInterval 1 s;
  // 0.8 s late against maxAge 0.3 s.
  const auto observer_refused = [](DetectorSpec spec, const std::string& what) {
    spec.Validate();
    try {
      spec.CheckObserverLink();
      ADD_FAILURE() << "accepted; expected " << what;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  d = Plausibility();
  d.plausibility.rate_hz = 0.5;
  observer_refused(d, "reads an observer link (rate 0.5 Hz, latency 0.1 s) on a vehicle whose law "
                      "reads no beacons: its beacons come every 2 s, more than maxInterval=1 s");
  d = Plausibility();
  d.plausibility.latency_s = 0.8;
  observer_refused(d, "its latency 0.8 s is more than maxAge=0.3 s");
  Plausibility().CheckObserverLink();
  d = Plausibility();
  d.plausibility.range_tol_m = -0.5;
  refused(d, "rangeTolerance=-0.5");
  d = Plausibility();
  d.plausibility.length_m = 101.0;
  refused(d, "length=101");
  // A law's link: its rate and latency against the thresholds.
  V2vLinkParams law;
  law.latency_s = 0.6;
  try {
    Plausibility().CheckAgainstLawLink("cacc", "e.xml:3", law);
    ADD_FAILURE() << "accepted a law link older than maxAge";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("controller 'cacc' (e.xml:3) law's link (beaconRate 10, "
                                         "beaconLatency 0.6): its latency 0.6 s is more than maxAge=0.3 s"),
              std::string::npos)
        << e.what();
  }
  law.latency_s = 0.1;
  Plausibility().CheckAgainstLawLink("cacc", "e.xml:3", law);
}

}  // namespace
}  // namespace accattack
