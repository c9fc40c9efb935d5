// Contracts of the reference ODE engine that need no SUMO: equilibrium, the discrete update,
// agreement of the integrators, collisions, outputs and the command line.
#include "engine/ode/ode_engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/ode/string_dynamics.h"
#include "model/actuator.h"
#include "model/idm.h"
#include "model/ovrv.h"
#include "ode_test_util.h"

namespace accattack {
namespace {

using testing::LoadPaperCase;
using testing::OdeRun;
using testing::PaperCaseNames;
using testing::PaperDir;
using testing::SimulateInMemory;
using testing::RunOnOde;
using testing::TempDir;

OdeOptions Options(Integrator integrator, std::optional<double> dt = std::nullopt) {
  OdeOptions opt;
  opt.integrator = integrator;
  opt.dt = dt;
  return opt;
}

constexpr Integrator kAll[] = {Integrator::kEuler, Integrator::kRk4, Integrator::kDopri5};

TEST(OdeEngine, BaselineStaysInTheEquilibriumOfTheLaws) {
  // The paper string starts at 21 m/s with the equilibrium spacings of OVRV (vehicle 2) and
  // IDM (the humans); without attack nothing may move away from it, whatever the integrator.
  const Experiment exp = LoadPaperCase("baseline");
  const OdeScenario sc = LoadOdeScenario(exp);
  for (const Integrator integrator : kAll) {
    const OdeRun run = SimulateInMemory(exp, Options(integrator));
    ASSERT_EQ(run.speeds.size(), 2001u);
    for (const OdeVehicle& v : sc.vehicles) {
      const size_t i = run.Index(v.id);
      const double s_eq =
          v.kind == DriverKind::kProfile ? NAN : v.controller->law().EquilibriumSpacing(21.0);
      for (size_t k = 0; k < run.speeds.size(); ++k) {
        ASSERT_NEAR(run.speeds[k][i], 21.0, 1e-9) << ToString(integrator) << " " << v.id;
        if (!std::isnan(s_eq)) {
          ASSERT_NEAR(run.spacings[k][i], s_eq, 1e-6) << ToString(integrator) << " " << v.id;
        }
      }
    }
    EXPECT_TRUE(run.collisions.empty());
  }
}

TEST(OdeEngine, ZeroAttackReproducesTheBaseline) {
  TempDir dir("zero-attack");
  testing::WriteText(dir / "zero.xml",
                     "<attacks><attack id=\"zero\" type=\"additive\" spacing=\"0*s\" "
                     "relativeSpeed=\"0*dv\" vehicles=\"v2\" begin=\"50\" end=\"80\"/></attacks>");
  const Experiment base = LoadPaperCase("baseline");
  const Experiment zero = LoadExperiment(PaperDir() / "experiment.xml", dir / "zero.xml");
  for (const Integrator integrator : kAll) {
    const OdeRun a = SimulateInMemory(base, Options(integrator));
    const OdeRun b = SimulateInMemory(zero, Options(integrator));
    ASSERT_EQ(a.speeds.size(), b.speeds.size());
    // euler and rk4 (window edges on the sampling grid) take the same steps: bit for bit.
    // dopri5 ends steps at the window edges, so its steps differ: rounding only.
    const double tol = integrator == Integrator::kDopri5 ? 1e-9 : 0.0;
    EXPECT_LE(testing::MaxSpeedDifference(a, b, static_cast<long>(a.speeds.size())), tol)
        << ToString(integrator);
    EXPECT_EQ(b.attack_active[500][b.Index("v2")], 1);
    EXPECT_EQ(b.attack_active[800][b.Index("v2")], 0);
  }
}

TEST(OdeEngine, EulerIsSumosUpdateWrittenOut) {
  // The small scenario: v1 follows v(t) = 20 - 8 sin(t/2), v2 is OVRV under an attack on
  // [5, 10), v3 an IDM human. Every step must be v_{k+1} = clip(v_k + sat(a_k) dt, 0, vmax),
  // x_{k+1} = x_k + v_{k+1} dt, with a_k from the state at t_k (seed eq. 3.4-3.7).
  testing::ScenarioText s;
  TempDir dir("euler-contract");
  const auto file = testing::WriteScenario(dir, s);
  {
    std::string text = testing::ReadText(file);
    text.replace(text.find("speed=\"20\""), 10, "speed=\"20 - 8*sin(t/2)\"");
    testing::WriteText(file, text);
  }
  const Experiment exp = LoadExperiment(file);
  const double dt = exp.step_length;
  const OdeRun run = SimulateInMemory(exp, Options(Integrator::kEuler));
  const size_t i1 = run.Index("v1"), i2 = run.Index("v2"), i3 = run.Index("v3");
  OvrvParams ovrv;  // the experiment's controller is the paper's (seed Table 2)
  const ActuatorLimits acc_lim{1.4, 2.5, 30.0};
  IdmParams idm;  // HumanVType(): seed Table 1, v0 = min(30, 33.34)
  const ActuatorLimits human_lim{1.4, 2.5, 30.0};
  long attacked = 0;
  for (size_t k = 0; k + 1 < run.speeds.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    const auto& v = run.speeds[k];
    const auto& x = run.positions[k];
    // ACC: falsified spacing s' = s - 0.5 s inside [5, 10).
    Observation o2{run.spacings[k][i2], v[i1] - v[i2], v[i2], true};
    if (t >= 5.0 && t < 10.0) {
      o2.s = o2.s + (-0.5 * o2.s);
      ++attacked;
    }
    EXPECT_NEAR(run.speeds[k + 1][i2], NextSpeed(v[i2], OvrvAccel(o2, ovrv), dt, acc_lim), 1e-12)
        << "t = " << t;
    const Observation o3{run.spacings[k][i3], v[i2] - v[i3], v[i3], true};
    EXPECT_NEAR(run.speeds[k + 1][i3], NextSpeed(v[i3], IdmAccel(o3, idm), dt, human_lim), 1e-12)
        << "t = " << t;
    EXPECT_NEAR(run.speeds[k + 1][i1], 20.0 - 8.0 * std::sin((t + dt) / 2.0), 1e-12);
    for (const size_t i : {i1, i2, i3}) {
      EXPECT_EQ(run.positions[k + 1][i], x[i] + run.speeds[k + 1][i] * dt) << "t = " << t;
    }
  }
  EXPECT_EQ(attacked, 50);
}

// The largest speed difference between rk4 and dopri5 at dt = 0.01 s, before any collision.
// The bound: the RHS is smooth between attack-window edges except where a law or a bound
// switches (acceleration saturation, IDM's max(0, .) in s*, a speed reaching 0 or vmax). There
// rk4's local error drops from O(h^5) to O(h^2); halving its step changes the speeds by at most
// 2.7e-6 m/s on these cases (Case 4, where vehicle 2 brakes to a stop), below 1e-10 m/s where
// nothing switches (baseline, Cases 1-2). dopri5 rejects steps at the kinks until its estimate
// meets rtol = 1e-8 (1e-12 changes its speeds by < 1e-6 m/s). So the disagreement is rk4's
// error: 1e-5 m/s covers the worst case (3.1e-6 m/s measured) with a margin of 3, and the
// second check ties it to rk4's own step-halving error estimate case by case.
constexpr double kRk4VsDopri5Tolerance = 1e-5;  // [m/s]

TEST(OdeEngine, Rk4AndDopri5AgreeAtDt001OnEveryPaperCase) {
  for (const std::string& name : PaperCaseNames()) {
    const Experiment exp = LoadPaperCase(name);
    const OdeRun rk4 = SimulateInMemory(exp, Options(Integrator::kRk4, 0.01));
    const OdeRun rk4_half = SimulateInMemory(exp, Options(Integrator::kRk4, 0.005));
    const OdeRun dp = SimulateInMemory(exp, Options(Integrator::kDopri5, 0.01));
    ASSERT_EQ(rk4.speeds.size(), 20001u);
    ASSERT_EQ(dp.speeds.size(), 20001u);
    const long last = std::min(rk4.FirstCollisionSample(0.01), dp.FirstCollisionSample(0.01));
    const double diff = testing::MaxSpeedDifference(rk4, dp, last);
    EXPECT_LE(diff, kRk4VsDopri5Tolerance) << name;
    // rk4 at h/2 on rk4's grid (every other sample) estimates rk4's own error at h.
    double halving = 0.0;
    for (long k = 0; k < last; ++k) {
      for (size_t i = 0; i < rk4.ids.size(); ++i) {
        halving = std::max(halving, std::abs(rk4.speeds[k][i] - rk4_half.speeds[2 * k][i]));
      }
    }
    // Self-consistency: the disagreement is rk4's own error (order >= 1 at the kinks, so at
    // most twice the step-halving change), not a fault of either integrator.
    EXPECT_LE(diff, 2.0 * halving + 1e-9) << name;
    std::cout << "[ rk4 vs dopri5 ] " << name << ": max |dv| = " << testing::Sci(diff)
              << " m/s (rk4 step-halving change " << testing::Sci(halving) << ") over " << last
              << " samples\n";
  }
}

TEST(OdeEngine, ContinuousIntegratorsConvergeOnASmoothCase) {
  // Case 2 reaches no saturation: rk4 must show its order against a tight dopri5 reference.
  const Experiment exp = LoadPaperCase("case2");
  OdeOptions ref_opt = Options(Integrator::kDopri5, 0.02);
  ref_opt.rtol = 1e-12;
  const OdeRun ref = SimulateInMemory(exp, ref_opt);
  const OdeRun coarse = SimulateInMemory(exp, Options(Integrator::kRk4, 0.04));
  const OdeRun fine = SimulateInMemory(exp, Options(Integrator::kRk4, 0.02));
  double e_coarse = 0.0, e_fine = 0.0;
  for (size_t k = 0; k < ref.speeds.size(); ++k) {
    for (size_t i = 0; i < ref.ids.size(); ++i) {
      e_fine = std::max(e_fine, std::abs(fine.speeds[k][i] - ref.speeds[k][i]));
      if (k % 2 == 0) {
        e_coarse = std::max(e_coarse, std::abs(coarse.speeds[k / 2][i] - ref.speeds[k][i]));
      }
    }
  }
  EXPECT_GT(e_coarse / e_fine, 8.0) << e_coarse << " vs " << e_fine;  // order >= 3
}

TEST(OdeEngine, MetricsOfTheThreeIntegratorsAgreeWithinOnePercentOnCases1To3) {
  for (const char* name : {"case1", "case2", "case3"}) {
    const Experiment exp = LoadPaperCase(name);
    std::map<Integrator, nlohmann::ordered_json> summary;
    TempDir dir("metrics");
    for (const Integrator integrator : kAll) {
      RunOptions run;
      run.out_dir = dir / ToString(integrator);
      summary[integrator] = RunOnOde(exp, Options(integrator), run);
    }
    const auto& ref = summary[Integrator::kDopri5];
    for (const Integrator integrator : {Integrator::kEuler, Integrator::kRk4}) {
      const auto& s = summary[integrator];
      const double asv = s["asv_mps"].get<double>(), asv_ref = ref["asv_mps"].get<double>();
      EXPECT_LE(std::abs(asv - asv_ref), 0.01 * asv_ref) << name << " " << ToString(integrator);
      for (const auto& [vehicle, fuel] : ref["fuel_l"].items()) {
        const double f = s["fuel_l"][vehicle].get<double>(), f_ref = fuel.get<double>();
        EXPECT_LE(std::abs(f - f_ref), 0.01 * f_ref)
            << name << " " << ToString(integrator) << " " << vehicle;
      }
      std::cout << "[ metrics ] " << name << " " << ToString(integrator) << " vs dopri5: asv "
                << s["asv_mps"] << " vs " << ref["asv_mps"] << " ("
                << testing::Sci(asv / asv_ref - 1) << "), fuel_mean " << s["fuel_mean_l"] << " vs "
                << ref["fuel_mean_l"] << "\n";
    }
  }
}

TEST(OdeEngine, CollisionIsFirstContactAndTheRunGoesOn) {
  const Experiment exp = LoadPaperCase("case5");
  for (const Integrator integrator : kAll) {
    const OdeRun run = SimulateInMemory(exp, Options(integrator));
    ASSERT_FALSE(run.collisions.empty()) << ToString(integrator);
    EXPECT_EQ(run.speeds.size(), 2001u) << "the run continues after the collision";
    for (const CollisionEvent& c : run.collisions) {
      const size_t i = run.Index(c.collider);
      const long k = std::lround(c.time / 0.1);
      ASSERT_GT(k, 0);
      EXPECT_LE(run.spacings[k][i], 0.0) << ToString(integrator) << " " << c.collider;
      EXPECT_GT(run.spacings[k - 1][i], 0.0) << ToString(integrator) << " " << c.collider;
      // The victim is the vehicle ahead.
      const OdeScenario sc = LoadOdeScenario(exp);
      for (size_t j = 1; j < sc.vehicles.size(); ++j) {
        if (sc.vehicles[j].id == c.collider) {
          EXPECT_EQ(sc.vehicles[j - 1].id, c.victim);
        }
      }
    }
  }
}

TEST(OdeEngine, SamplingStepAndOutputs) {
  const Experiment exp = LoadPaperCase("case1");
  TempDir dir("dt");
  RunOptions run;
  run.out_dir = dir / "out";
  const auto summary = RunOnOde(exp, Options(Integrator::kEuler, 0.05), run);
  EXPECT_EQ(summary["engine"], "ode");
  EXPECT_EQ(summary["step_length_s"].get<double>(), 0.05);
  EXPECT_EQ(summary["end_s"].get<double>(), 200.0);
  EXPECT_EQ(summary["trajectory_rows"].get<long>(), 4001 * 10);
  EXPECT_EQ(summary["acc_vehicles"]["v2"]["attacked_steps"].get<long>(), 600);
  for (const char* f : {"trajectories.csv", "summary.json", "vehicles.csv"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(run.out_dir / f)) << f;
  }
  const testing::CsvTable veh = testing::ReadCsv(run.out_dir / "vehicles.csv");
  EXPECT_EQ(veh.rows.size(), 10u);
}

TEST(OdeEngine, OptionsAreValidated) {
  OdeOptions opt;
  opt.dt = 0.0;
  EXPECT_THROW(opt.Validate(), InvalidInput);
  opt = OdeOptions{};
  opt.rtol = 1e-6;  // euler has no tolerance
  EXPECT_THROW(opt.Validate(), InvalidInput);
  opt.integrator = Integrator::kDopri5;
  EXPECT_NO_THROW(opt.Validate());
  opt.rtol = 0.5;
  EXPECT_THROW(opt.Validate(), InvalidInput);
  EXPECT_THROW(ParseIntegrator("rk45"), InvalidInput);
  const Experiment exp = LoadPaperCase("baseline");
  EXPECT_THROW(SimulateInMemory(exp, Options(Integrator::kEuler, 500.0)), InvalidInput);
}

// ---------------------------------------------------------------------------------------------
// The command line.


TEST(OdeCli, RunsTheEngineAndRejectsMisplacedOptions) {
  TempDir dir("ode-cli");
  const std::string exp = testing::Q(PaperDir() / "experiment.xml");
  const std::string case3 = " --attacks " + testing::Q(PaperDir() / "attacks" / "case3.xml");
  auto r = testing::RunCli("run " + exp + case3 + " --engine ode --integrator dopri5 --out " +
                           testing::Q(dir / "out"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("asv_mps="), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(testing::ReadText(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["engine"], "ode");
  EXPECT_EQ(summary["acc_vehicles"]["v2"]["attack"], "case3");

  r = testing::RunCli("run " + exp + " --integrator rk4 --out " + testing::Q(dir / "x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--integrator applies to --engine ode only"), std::string::npos)
      << r.output;
  r = testing::RunCli("run " + exp + " --engine ode --rtol 1e-6 --out " + testing::Q(dir / "x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("only --integrator dopri5 has a tolerance"), std::string::npos)
      << r.output;
  r = testing::RunCli("run " + exp + " --engine ode --dt -0.1 --out " + testing::Q(dir / "x"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

TEST(OdeCli, UnsupportedScenarioExitsWithInvalidInput) {
  TempDir dir("ode-cli-bad");
  testing::ScenarioText s;
  s.net = testing::NetXml(/*lanes=*/3);
  const auto file = testing::WriteScenario(dir, s);
  const auto r =
      testing::RunCli("run " + testing::Q(file) + " --engine ode --out " + testing::Q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("has 3 lanes; several lanes are outside what the ODE engine models"),
            std::string::npos)
      << r.output;
}

#ifdef ACC_ATTACK_TEST_WITHOUT_SUMO
TEST(OdeCli, WithoutSumoTheSumoEngineSaysSoAndOdeRuns) {
  TempDir dir("no-sumo");
  const std::string exp = testing::Q(PaperDir() / "experiment.xml");
  auto r = testing::RunCli("run " + exp + " --out " + testing::Q(dir / "sumo"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("built without SUMO"), std::string::npos) << r.output;
  r = testing::RunCli("run " + exp + " --engine ode --out " + testing::Q(dir / "ode"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}
#endif

}  // namespace
}  // namespace accattack
