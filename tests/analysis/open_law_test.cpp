// Laws are open types (issue 30): a law that only this test file knows, registered at run time
// through model/law_registry.h, is loaded from an experiment file by model="...", driven by the
// pipeline with its own state, widened by the conservative fallback, and analysed by check and
// the linearisation, without any switch in plugin/ naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "analysis/linearization.h"
#include "check/check.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "model/law_registry.h"
#include "pipeline/fallback.h"
#include "pipeline/vehicle_pipeline.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::TempDir;
using testing::WriteText;

// a = k1 (s - eta - tau v) + k2 dv: OVRV's formula (seed eq. 3.6) written afresh, so check's
// numbers for it must equal OVRV's closed forms. It has no closed-form partials (the interface's
// central differences apply), and a state that counts its steps.
struct TestParams {
  double k1 = 0.02, k2 = 0.13, eta = 21.51, tau = 1.71, cruise_speed = 30.0;
};

struct StepCount final : LawState {
  long steps = 0;
  void CopyFrom(const LawState& other) override {
    steps = static_cast<const StepCount&>(other).steps;
  }
};

class TestGapLaw final : public CarFollowingLaw {
 public:
  explicit TestGapLaw(const TestParams& p) : p_(p) {}
  double Accel(const Observation& o) const override {
    if (!o.has_leader) return 0.4 * (p_.cruise_speed - o.v);
    return p_.k1 * (o.s - p_.eta - p_.tau * o.v) + p_.k2 * o.dv;
  }
  std::unique_ptr<LawState> NewState() const override { return std::make_unique<StepCount>(); }
  double Step(const LawInput& in, LawState* state) const override {
    if (state != nullptr) ++static_cast<StepCount*>(state)->steps;
    return Accel(in.obs);
  }
  double EquilibriumSpacing(double v) const override { return p_.eta + p_.tau * v; }
  std::string Name() const override { return "test-gap"; }
  std::string Describe() const override { return "test-gap k1=" + FormatNumber(p_.k1); }
  std::shared_ptr<const CarFollowingLaw> WithLargerGaps(double gap,
                                                       double time_gap) const override {
    TestParams q = p_;
    q.eta += gap;
    q.tau += time_gap;
    return std::make_shared<TestGapLaw>(q);
  }
  const TestParams& params() const { return p_; }

 private:
  TestParams p_;
};

void RegisterTestLaw() {
  static const bool registered = [] {
    LawEntry e;
    e.name = "test-gap";
    e.attributes = {"k1", "k2", "eta", "tau"};
    e.read = [](const LawAttributes& r) -> std::shared_ptr<const CarFollowingLaw> {
      TestParams p;
      p.k1 = r.Double("k1", p.k1, {0.0, 10.0, true, false, "1/s^2"});
      p.k2 = r.Double("k2", p.k2);
      p.eta = r.Double("eta", p.eta);
      p.tau = r.Double("tau", p.tau);
      p.cruise_speed = r.speed_max();
      return std::make_shared<TestGapLaw>(p);
    };
    RegisterLaw(std::move(e));
    return true;
  }();
  (void)registered;
}

// The paper's experiment with vehicle 2 driven by `controller` (one <controller id="c" ...>).
std::filesystem::path WriteExperiment(const TempDir& dir, const std::string& name,
                                      const std::string& controller) {
  const std::filesystem::path file = dir / name;
  WriteText(file, "<experiment>\n"
                  "  <sumo config=\"" + (PaperDir() / "paper.sumocfg").string() +
                      "\" step-length=\"0.1\" end=\"200\"/>\n"
                  "  " + controller + "\n"
                  "  <acc vehicles=\"v2\" controller=\"c\"/>\n"
                  "  <profile vehicles=\"v1\" speed=\"21\"/>\n"
                  "  <attacks file=\"" + (PaperDir() / "attacks" / "case2.xml").string() +
                      "\"/>\n"
                  "  <metrics asvVehicles=\"v2 v3\" asvBegin=\"50\" asvEnd=\"200\" "
                  "referenceSpeed=\"21\"/>\n"
                  "</experiment>\n");
  return file;
}

const char* const kParams = "k1=\"0.05\" k2=\"0.3\" eta=\"5\" tau=\"1.2\" accelMax=\"1.4\" "
                            "decelMax=\"2.5\" speedMax=\"30\" sensorRange=\"1000\"";

TEST(OpenLaw, ARegisteredLawLoadsRunsAndIsAnalysedLikeTheBuiltInItEquals) {
  RegisterTestLaw();
  TempDir dir("open-law");
  const Experiment own =
      LoadExperiment(WriteExperiment(dir, "own.xml", std::string("<controller id=\"c\" "
                                                                 "model=\"test-gap\" ") +
                                                         kParams + "/>"));
  const Experiment ovrv =
      LoadExperiment(WriteExperiment(dir, "ovrv.xml", std::string("<controller id=\"c\" "
                                                                  "model=\"OVRV\" ") +
                                                          kParams + "/>"));
  const AccController& c = *own.controllers.at("c").controller;
  ASSERT_EQ(c.law().Name(), "test-gap");
  EXPECT_DOUBLE_EQ(c.limits().decel_max, 2.5) << "the controller's own attributes still apply";

  // The pipeline drives it with the vehicle's own state; a null state keeps nothing.
  const std::unique_ptr<LawState> state = c.law().NewState();
  const Observation truth{30.0, -1.0, 20.0, true};
  const Perception p = Perceive(c, truth, {}, nullptr, false, nullptr, {}, {});
  const ControlStep step = Control(p, Decide(c, p), 0.1, state.get());
  Control(p, Decide(c, p), 0.1, state.get());
  Control(p, Decide(c, p), 0.1, nullptr);
  EXPECT_EQ(static_cast<const StepCount&>(*state).steps, 2);
  EXPECT_NEAR(step.accel_law, 0.05 * (30.0 - 5.0 - 1.2 * 20.0) + 0.3 * -1.0, 1e-12);

  // The conservative fallback widens it through its own WithLargerGaps.
  ConservativeParams widen;
  const std::shared_ptr<const AccController> wider = ConservativeController(c, widen);
  EXPECT_NEAR(wider->law().EquilibriumSpacing(20.0), 15.0 + 2.2 * 20.0, 1e-12);

  // The linearisation: central differences of the law equal OVRV's closed form.
  const RdcPartials d = LawPartials(c.law(), {40.0, 0.5, 20.0, true});
  EXPECT_NEAR(d.f_s, 0.05, 1e-9);
  EXPECT_NEAR(d.f_dv, 0.3, 1e-9);
  EXPECT_NEAR(d.f_v, -0.05 * 1.2, 1e-9);

  // check: the same verdict, equilibrium and partials as model="OVRV" with these parameters.
  const AttackSet attacks = LoadAttacks(PaperDir() / "attacks" / "case2.xml");
  const CheckReport mine = CheckAttacks(attacks, &own, CheckOptions{});
  const CheckReport theirs = CheckAttacks(attacks, &ovrv, CheckOptions{});
  EXPECT_NE(mine.controller.find("test-gap k1=0.05"), std::string::npos) << mine.controller;
  ASSERT_EQ(mine.attacks.size(), 1u);
  ASSERT_EQ(theirs.attacks.size(), 1u);
  const VehicleLinearisation& a = mine.attacks[0].stability.vehicle;
  const VehicleLinearisation& b = theirs.attacks[0].stability.vehicle;
  ASSERT_TRUE(a.equilibrium.exists) << a.note;
  EXPECT_NEAR(a.equilibrium.spacing, b.equilibrium.spacing, 1e-9);
  EXPECT_NEAR(a.partials.partials.f_s, b.partials.partials.f_s, 1e-9);
  EXPECT_NEAR(a.partials.partials.f_dv, b.partials.partials.f_dv, 1e-9);
  EXPECT_NEAR(a.partials.partials.f_v, b.partials.partials.f_v, 1e-9);
  EXPECT_EQ(mine.attacks[0].set.in_set, theirs.attacks[0].set.in_set);
  EXPECT_EQ(mine.attacks[0].stability.string_stable, theirs.attacks[0].stability.string_stable);
  EXPECT_NEAR(mine.nominal.criterion, theirs.nominal.criterion, 1e-9);
}

TEST(OpenLaw, ARegisteredLawsAttributesAreCheckedAsTheLoadersOwn) {
  RegisterTestLaw();
  TempDir dir("open-law-bad");
  const auto message = [&](const std::string& controller) {
    try {
      LoadExperiment(WriteExperiment(dir, "bad.xml", controller));
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string where = (dir / "bad.xml").string() + ":3: <controller> ";
  EXPECT_EQ(message("<controller id=\"c\" model=\"test-gap\" k1=\"0\"/>"),
            where + "k1=0, expected > 0 and <= 10 [1/s^2]");
  const std::string unknown = message("<controller id=\"c\" model=\"test-gap\" ks=\"1\"/>");
  EXPECT_NE(unknown.find(where + "unknown attribute 'ks' (allowed: id, model, accelMax, "),
            std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("nonFiniteAccel, actuatorLag, k1, k2, eta, tau)"), std::string::npos) << unknown;
}

TEST(OpenLaw, AnUnknownModelListsEveryRegisteredLaw) {
  RegisterTestLaw();
  TempDir dir("open-law-unknown");
  try {
    LoadExperiment(WriteExperiment(dir, "pid.xml", "<controller id=\"c\" model=\"PID\"/>"));
    FAIL() << "model=\"PID\" was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "pid.xml").string() +
                  ":3: <controller> attribute model=\"PID\": expected OVRV, IDM, ACC, CACC, "
                  "linear, expression, PlexeACC, Ploeg, PATH, Flatbed, Consensus or test-gap");
  }
  EXPECT_EQ(LawNamesText(), "OVRV, IDM, ACC, CACC, linear, expression, PlexeACC, Ploeg, PATH, "
            "Flatbed, Consensus or test-gap");
}

TEST(OpenLaw, RegisteringATakenNameIsRefused) {
  LawEntry e;
  e.name = "IDM";
  e.read = [](const LawAttributes&) -> std::shared_ptr<const CarFollowingLaw> { return nullptr; };
  try {
    RegisterLaw(e);
    FAIL() << "a second IDM was registered";
  } catch (const InvalidInput& err) {
    EXPECT_EQ(std::string(err.what()), "RegisterLaw: a law named 'IDM' is registered already");
  }
}

}  // namespace
}  // namespace accattack
