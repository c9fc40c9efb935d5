// SUMO (embedded libsumo) and the ODE engine's euler integrator on every paper case: the same
// speeds at every step, the same collisions, the same summary keys and metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "engine/ode/ode_engine.h"
#include "sumo_test_util.h"
#include "session/run_options.h"
#include "engine/sumo/sumo_adapter.h"
#include "ode_test_util.h"

namespace accattack {
namespace {

using testing::RunOnSumo;
using testing::RunOnOde;

using testing::PaperCaseNames;

struct Pair {
  nlohmann::ordered_json sumo, ode;
  testing::Series sumo_rows, ode_rows;
};

class SumoVsOde : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("sumo-vs-ode");
    for (const std::string& name : PaperCaseNames()) {
      const Experiment exp = testing::LoadPaperCase(name);
      RunOptions opt;
      opt.out_dir = *dir_ / ("sumo-" + name);
      Pair p;
      auto sumo = MakeEmbeddedSumo();  // libsumo: one simulation at a time, started and closed
      p.sumo = RunOnSumo(exp, *sumo, opt);
      p.sumo_rows = testing::ReadSeries(opt.out_dir / "trajectories.csv");
      opt.out_dir = *dir_ / ("ode-" + name);
      p.ode = RunOnOde(exp, OdeOptions{}, opt);  // euler at the experiment's step
      p.ode_rows = testing::ReadSeries(opt.out_dir / "trajectories.csv");
      runs_[name] = std::move(p);
    }
  }
  static void TearDownTestSuite() {
    runs_.clear();
    delete dir_;
  }
  static double FirstCollision(const nlohmann::ordered_json& summary) {
    double t = INFINITY;
    for (const auto& c : summary["collisions"]) t = std::min(t, c["time"].get<double>());
    return t;
  }

  static inline testing::TempDir* dir_ = nullptr;
  static inline std::map<std::string, Pair> runs_;
};

// SUMO-NOTES: SUMO's IDM at the default stepping is one explicit Euler step, leaders' speeds
// are the previous step's, and positions advance semi-implicitly: euler computes the same
// arithmetic, so only rounding (the order of a few additions) may differ.
constexpr double kSpeedTolerance = 1e-6;     // [m/s], issue 4
constexpr double kPositionTolerance = 1e-6;  // [m]

TEST_F(SumoVsOde, EulerGivesSumosSpeedsAtEveryStepUntilACollision) {
  for (const std::string& name : PaperCaseNames()) {
    const Pair& p = runs_.at(name);
    const double t_collision = FirstCollision(p.sumo);
    ASSERT_EQ(p.sumo_rows.size(), p.ode_rows.size()) << name;
    double max_dv = 0.0, max_dx = 0.0, after = 0.0;
    long compared = 0;
    for (const auto& [vehicle, sumo] : p.sumo_rows) {
      const auto& ode = p.ode_rows.at(vehicle);
      ASSERT_EQ(sumo.size(), ode.size()) << name << " " << vehicle;
      for (size_t k = 0; k < sumo.size(); ++k) {
        ASSERT_EQ(sumo[k].t, ode[k].t);
        const double dv = std::abs(sumo[k].speed - ode[k].speed);
        if (sumo[k].t < t_collision) {
          max_dv = std::max(max_dv, dv);
          max_dx = std::max(max_dx, std::abs(sumo[k].pos - ode[k].pos));
          ++compared;
        } else {
          after = std::max(after, dv);
        }
      }
    }
    EXPECT_LE(max_dv, kSpeedTolerance) << name;
    EXPECT_LE(max_dx, kPositionTolerance) << name;
    EXPECT_GT(compared, 0) << name;
    std::cout << "[ SUMO vs euler ] " << name << ": max |dv| = " << testing::Sci(max_dv)
              << " m/s, max |dx| = " << testing::Sci(max_dx) << " m over " << compared
              << " vehicle-samples before the first collision (t = " << t_collision
              << " s); after it max |dv| = " << testing::Sci(after) << " m/s\n";
  }
}

TEST_F(SumoVsOde, SameCollisions) {
  for (const std::string& name : PaperCaseNames()) {
    const Pair& p = runs_.at(name);
    EXPECT_EQ(p.sumo["collisions"], p.ode["collisions"]) << name;
  }
  EXPECT_FALSE(runs_.at("case5").sumo["collisions"].empty());
}

TEST_F(SumoVsOde, SameSummaryKeysAndMetrics) {
  for (const std::string& name : PaperCaseNames()) {
    const Pair& p = runs_.at(name);
    std::vector<std::string> sumo_keys, ode_keys;
    for (const auto& [k, v] : p.sumo.items()) {
      if (k != "transport") sumo_keys.push_back(k);  // how SUMO was reached: SUMO's only
    }
    for (const auto& [k, v] : p.ode.items()) ode_keys.push_back(k);
    EXPECT_EQ(sumo_keys, ode_keys) << name;
    EXPECT_EQ(p.sumo["engine"], "sumo");
    EXPECT_EQ(p.ode["engine"], "ode");
    EXPECT_EQ(p.sumo["trajectory_rows"], p.ode["trajectory_rows"]) << name;
    EXPECT_EQ(p.sumo["acc_vehicles"], p.ode["acc_vehicles"]) << name;
    const double asv = p.sumo["asv_mps"].get<double>();
    EXPECT_NEAR(p.ode["asv_mps"].get<double>(), asv, 1e-9 * std::max(1.0, asv)) << name;
    for (const auto& [vehicle, fuel] : p.sumo["fuel_l"].items()) {
      EXPECT_NEAR(p.ode["fuel_l"][vehicle].get<double>(), fuel.get<double>(), 1e-9)
          << name << " " << vehicle;
    }
  }
}

}  // namespace
}  // namespace accattack
