// The V2V channel as one stage (issue 30), on embedded SUMO: a CACC platoon whose law's link
// has a 0.3 s latency and loses 20 % of the beacons, with the crosscheck detector and the fusion
// fallback. At every step the law, the crosscheck detector and the fusion read the same
// received beacons (after the V2V attack on p4), read back from what each consumer used: the
// law's fed beacon (ControlStep::v2v_perceived, the trajectories' beacon_* columns), the
// detector's Detector::BeaconsRead and the fusion's MitigationOutcome::beacons. And a
// crosscheck whose own link differs from the law's is refused at load, naming both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine_factory.h"
#include "io/experiment.h"
#include "model/law_registry.h"
#include "session/run_options.h"
#include "session/run_session.h"
#include "sumo_test_util.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;

std::filesystem::path Platoon() { return SourceDir() / "scenarios" / "platoon"; }

// The platoon of scenarios/platoon/experiment_detect.xml with a lossy, late law link, the V2V
// attack on p4 and the fusion fallback on the crosscheck detector (`crosscheck`: its element).
std::string PlatoonXml(const std::string& crosscheck) {
  return "<experiment>\n"
         "  <sumo config=\"" + (Platoon() / "platoon.sumocfg").string() +
         "\" step-length=\"0.1\" end=\"150\"/>\n"
         "  <controller id=\"cacc\" model=\"CACC\" tau=\"0.6\" minGap=\"2.5\" length=\"5\" "
         "tauCACCToACC=\"1.0\" accelMax=\"3\" decelMax=\"9\" speedMax=\"30\" sensorRange=\"250\" "
         "beaconRate=\"10\" beaconLatency=\"0.3\" beaconLoss=\"0.2\"/>\n"
         "  <acc vehicles=\"p1 p2 p3 p4 p5 p6 p7\" controller=\"cacc\"/>\n"
         "  <profile vehicles=\"p0\" beacons=\"true\" "
         "speed=\"25 - min(max(t - 30, 0), 10) + min(max(t - 70, 0), 10)\"/>\n"
         "  <attacks file=\"" + (Platoon() / "attacks" / "v2v.xml").string() + "\"/>\n"
         "  <noise spacing=\"0.2\" relativeSpeed=\"0.1\" seed=\"1\"/>\n"
         "  " + crosscheck + "\n"
         "  <mitigation detector=\"crosscheck\" action=\"fusion\"/>\n"
         "</experiment>\n";
}

TEST(V2vChannelRun, LawCrosscheckAndFusionReadTheSameReceivedBeaconsAtEveryStep) {
  TempDir dir("channel");
  const auto file = dir.path() / "e.xml";
  WriteText(file, PlatoonXml(R"(<detector id="crosscheck" type="crosscheck" sigma="0.15" drift="1" threshold="10"/>)"));
  const Experiment exp = LoadExperiment(file);
  ASSERT_EQ(exp.detectors.size(), 1u);
  const double dt = 0.1;
  struct Seen {
    std::optional<Beacon> newest;  // the newest beacon the detector has read on this track
    bool attacked = false;         // p4's V2V attack was on when it arrived
  };
  std::map<std::string, Seen> seen;
  long rows = 0, with_leader = 0, arrivals = 0, law_fed = 0, attacked_arrivals = 0, switched = 0;
  RunOptions opt;
  opt.on_row = [&](const TrajectoryRow& r, long k) {
    if (!r.control) return;  // p0 (a profile)
    ++rows;
    ASSERT_NE(r.detectors, nullptr) << r.vehicle;
    ASSERT_NE(r.mitigation, nullptr) << r.vehicle;
    const std::vector<Beacon>* det = r.detectors->detectors[0]->BeaconsRead();
    ASSERT_NE(det, nullptr) << r.vehicle << " at k " << k;
    // The fusion took in exactly the detector's beacons (the same vector of the channel).
    ASSERT_EQ(r.mitigation->beacons, det) << r.vehicle << " at k " << k;
    Seen& s = seen[std::string(r.vehicle)];
    if (r.leader_changed) s.newest.reset();  // a new sender: a new link
    if (r.truth.has_leader) ++with_leader;
    for (const Beacon& b : *det) {
      EXPECT_EQ(k - b.sent_k, 3) << r.vehicle << " at k " << k;  // 0.3 s late
      ++arrivals;
      // After the V2V attack: p4's beacons say p3 drives 2 m/s faster than it does.
      if (r.vehicle == "p4" && r.control->attack_active) {
        ++attacked_arrivals;
        EXPECT_NEAR(b.leader_speed_mps - r.control->v2v.leader_speed, 2.0, 1e-9);
      }
    }
    if (!det->empty()) {
      s.newest = det->back();
      s.attacked = r.control->attack_active;
    }
    const V2vInput& law = r.control->v2v_perceived;  // what the CACC law was fed
    const bool fresh = s.newest && r.t - s.newest->sent_s <= 1.0 + 1e-9;  // beaconTimeout 1 s
    ASSERT_EQ(law.received, fresh) << r.vehicle << " at k " << k;
    if (!law.received) return;
    ++law_fed;
    EXPECT_NEAR(law.age_s, static_cast<double>(k - s.newest->sent_k) * dt, 1e-9);
    EXPECT_EQ(law.leader_accel, s.newest->leader_accel_mps2) << r.vehicle << " at k " << k;
    if (r.control->attack_active == s.attacked) {
      EXPECT_EQ(law.leader_speed, s.newest->leader_speed_mps) << r.vehicle << " at k " << k;
    } else {
      // A beacon held across the attack's switch-on or switch-off: the attack stage falsifies
      // the law's newest beacon by the attack's state now, the channel's received beacons by
      // its state at their arrival (docs/architecture.md, "The V2V channel").
      ++switched;
      EXPECT_NEAR(std::abs(law.leader_speed - s.newest->leader_speed_mps), 2.0, 1e-9);
    }
  };
  auto sumo = MakeEmbeddedSumo();
  const auto summary = testing::RunOnSumo(exp, *sumo, opt);
  EXPECT_TRUE(summary["collisions"].empty());
  // 7 CACC vehicles over 150 s; 20 % of the beacons lost: about 80 % of the steps with a
  // leader get one (each vehicle's first 3 steps with a leader get none yet).
  EXPECT_GT(rows, 7 * 1000);
  const double share = static_cast<double>(arrivals) / static_cast<double>(with_leader);
  EXPECT_GT(share, 0.75);
  EXPECT_LT(share, 0.85);
  EXPECT_GT(law_fed, arrivals);  // held beacons between arrivals
  EXPECT_GT(attacked_arrivals, 400);  // 40-100 s on p4, 80 % of 600 steps
  EXPECT_LE(switched, 4);  // at most a few steps at p4's switch-on (40 s) and switch-off (100 s)
  std::cout << rows << " rows, " << arrivals << " arrivals (" << share << " of " << with_leader
            << " steps with a leader), the law fed " << law_fed << " times, " << switched
            << " held across p4's attack switch\n";
}


// A law only this test knows that reads its platoon leader's beacon and copies its
// acceleration: a = a_L (0 without the beacon). Every follower then drives the platoon leader's
// speed one step late, v(k + 1) = v_L(k) from equal speeds (the beacon of step k carries the
// leader's realised acceleration of the step to k), whatever the vehicles between them do; a
// law fed its predecessor's beacon would lag one step per vehicle.
class HeadCopyLaw final : public CarFollowingLaw {
 public:
  double Accel(const Observation& obs) const override {
    (void)obs;
    return 0.0;
  }
  double Step(const LawInput& in, LawState* state) const override {
    (void)state;
    return in.platoon_leader.received ? in.platoon_leader.leader_accel : 0.0;
  }
  bool UsesV2v() const override { return true; }
  bool ReadsBeaconsOf(LinkTopology topology) const override {
    (void)topology;
    return true;
  }
  double EquilibriumSpacing(double v) const override { return 10.0 + v; }
  std::string Name() const override { return "test-head-copy"; }
};

// The platoon with p1, p2, p4-p7 copying their platoon leader's acceleration and p3 on
// PlexeACC (it sends no beacons): p0 heads p1 and p2's platoon; p4 has none (its predecessor
// sends none); p4 heads p5-p7's. p0's speed is a sinusoid.
std::string HeadCopyXml() {
  return "<experiment>\n"
         "  <sumo config=\"" + (Platoon() / "platoon.sumocfg").string() +
         "\" step-length=\"0.1\" end=\"30\"/>\n"
         "  <controller id=\"copy\" model=\"test-head-copy\" accelMax=\"3\" decelMax=\"9\" "
         "speedMax=\"30\" sensorRange=\"250\"/>\n"
         "  <controller id=\"acc\" model=\"PlexeACC\" accelMax=\"3\" decelMax=\"9\" "
         "speedMax=\"30\" sensorRange=\"250\" accHeadwayTime=\"0.8\"/>\n"
         "  <acc vehicles=\"p1 p2 p4 p5 p6 p7\" controller=\"copy\"/>\n"
         "  <acc vehicles=\"p3\" controller=\"acc\"/>\n"
         "  <profile vehicles=\"p0\" beacons=\"true\" speed=\"25 + 2 * sin(0.5 * t)\"/>\n"
         "</experiment>\n";
}

TEST(V2vChannelRun, PlatoonLeaderLinkHearsTheHeadOfTheStringOfBeaconSendersOnEveryEngine) {
  static const bool registered = [] {
    LawEntry e;
    e.name = "test-head-copy";
    e.v2v_link = true;
    e.read = [](const LawAttributes&) -> std::shared_ptr<const CarFollowingLaw> {
      return std::make_shared<HeadCopyLaw>();
    };
    RegisterLaw(std::move(e));
    return true;
  }();
  (void)registered;
  TempDir dir("channel-head");
  const auto file = dir.path() / "e.xml";
  WriteText(file, HeadCopyXml());
  const Experiment exp = LoadExperiment(file);
  const std::map<std::string, std::string> head = {{"p1", "p0"}, {"p2", "p0"}, {"p5", "p4"},
                                                   {"p6", "p4"}, {"p7", "p4"}};
  for (const EngineKind kind : {EngineKind::kSumo, EngineKind::kTraci, EngineKind::kOde}) {
    std::map<std::string, std::vector<double>> speed;  // per vehicle, per step
    long fed = 0, unfed = 0;
    RunOptions opt;
    opt.on_row = [&](const TrajectoryRow& r, long k) {
      std::vector<double>& v = speed[std::string(r.vehicle)];
      ASSERT_EQ(v.size(), static_cast<size_t>(k)) << r.vehicle;
      v.push_back(r.speed);
      if (!r.control || r.vehicle == "p3") return;
      const V2vInput& b = r.control->platoon_leader;
      if (r.vehicle == "p4") {
        EXPECT_FALSE(b.received) << "p4 at k " << k;  // p3 sends no beacons
        ++unfed;
        return;
      }
      ASSERT_TRUE(b.received) << r.vehicle << " at k " << k;
      ++fed;
      // The platoon leader's speed of this step (sent now, no latency).
      EXPECT_EQ(b.leader_speed, speed.at(head.at(std::string(r.vehicle))).at(static_cast<size_t>(k)))
          << r.vehicle << " at k " << k;
    };
    EngineArgs args;
    args.engine = kind;
    const std::unique_ptr<Engine> engine = MakeEngine(exp, args);
    RunSession session(exp, opt, *engine);
    const auto summary = session.Run();
    EXPECT_TRUE(summary["collisions"].empty()) << ToString(kind);
    EXPECT_EQ(fed, 5 * 301) << ToString(kind);
    EXPECT_EQ(unfed, 301) << ToString(kind);
    // Each follower drives its platoon leader's speed one step late, with every vehicle between
    // them (p3 and p4 differ from p0: the chain restarted at p4).
    double p4_off = 0.0;
    for (const auto& [follower, leader] : head) {
      const std::vector<double>& v = speed.at(follower);
      const std::vector<double>& l = speed.at(leader);
      ASSERT_EQ(v.size(), 301u);  // t = 0 .. 30 s
      for (size_t k = 1; k < v.size(); ++k) {
        EXPECT_NEAR(v[k], l[k - 1], 1e-9) << follower << " at k " << k << " on " << ToString(kind);
      }
    }
    for (size_t k = 1; k < 301; ++k) {
      p4_off = std::max(p4_off, std::abs(speed.at("p4")[k] - speed.at("p0")[k - 1]));
    }
    EXPECT_GT(p4_off, 0.5) << "p4 drives at 25 m/s without a platoon leader";
  }
}

TEST(V2vChannelRun, CrosscheckLinkThatDiffersFromTheLawsIsRefusedNamingBoth) {
  TempDir dir("channel-refuse");
  const auto file = dir.path() / "e.xml";
  WriteText(file, PlatoonXml(R"(<detector id="crosscheck" type="crosscheck" latency="0.1" threshold="10"/>)"));
  try {
    (void)LoadExperiment(file);
    FAIL() << "a crosscheck latency of 0.1 s on a CACC link of 0.3 s was accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("e.xml:8: detector 'crosscheck' latency=0.1 differs from controller 'cacc' ("),
              std::string::npos) << m;
    EXPECT_NE(m.find("e.xml:3) beaconLatency=0.3"), std::string::npos) << m;
  }
  // The law's own values are accepted (no silently ignored attribute: they agree).
  WriteText(file, PlatoonXml(R"(<detector id="crosscheck" type="crosscheck" rate="10" latency="0.3" beaconNoise="0" threshold="10"/>)"));
  EXPECT_NO_THROW((void)LoadExperiment(file));
  WriteText(file, PlatoonXml(R"(<detector id="crosscheck" type="crosscheck" beaconNoise="0.1" threshold="10"/>)"));
  EXPECT_THROW((void)LoadExperiment(file), InvalidInput);
}

}  // namespace
}  // namespace accattack
