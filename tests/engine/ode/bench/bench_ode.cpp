// bench_ode: wall time of the paper's Case 3 (10 vehicles, 200 s, seed Section 4) per
// integrator of the ODE engine, in memory (integration and controller pipeline only) and as a
// full run writing trajectories.csv / summary.json / vehicles.csv; with SUMO, the same run on
// embedded SUMO for comparison.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "engine/ode/ode_engine.h"
#include "io/experiment.h"
#include "session/run_options.h"
#include "session/run_session.h"
#ifdef ACC_ATTACK_BENCH_SUMO
#include "sumo_test_util.h"
#endif

namespace accattack {
namespace {

#ifdef ACC_ATTACK_BENCH_SUMO
using testing::RunOnSumo;
#endif

const std::filesystem::path kPaper =
    std::filesystem::path(ACC_ATTACK_SOURCE_DIR) / "scenarios" / "paper";

const Experiment& Case3() {
  static const Experiment exp =
      LoadExperiment(kPaper / "experiment.xml", kPaper / "attacks" / "case3.xml");
  return exp;
}

std::filesystem::path OutDir(const char* tag) {
  return std::filesystem::temp_directory_path() /
         ("acc-attack-bench-" + std::string(tag) + "-" + std::to_string(::getpid()));
}

OdeOptions Options(Integrator integrator, double dt) {
  OdeOptions opt;
  opt.integrator = integrator;
  opt.dt = dt;
  return opt;
}

// Integration, the session and the vehicle pipeline, without files; rows go to a sink that
// just counts them.
void BM_OdeSimulate(benchmark::State& state, Integrator integrator, double dt) {
  const Experiment& exp = Case3();
  const OdeOptions opt = Options(integrator, dt);
  long rows = 0;
  RunOptions ro;  // no folder: the session keeps the run in memory
  ro.on_row = [&rows](const TrajectoryRow&, long) { ++rows; };
  OdeRunStats stats;
  for (auto _ : state) {
    OdeEngine engine(exp, opt);
    RunSession session(exp, ro, engine);
    session.Run();
    stats = engine.stats();
    benchmark::DoNotOptimize(rows);
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rejected"] = static_cast<double>(stats.rejected_steps);
  state.counters["rhs_evals"] = static_cast<double>(stats.rhs_evaluations);
  state.counters["samples"] = static_cast<double>(stats.samples);
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(exp.end, benchmark::Counter::kIsIterationInvariantRate);
}

// What `acc-attack run --engine ode` does after loading the experiment: scenario, run, files.
void BM_OdeRun(benchmark::State& state, Integrator integrator, double dt) {
  const Experiment& exp = Case3();
  RunOptions run;
  run.out_dir = OutDir(ToString(integrator));
  const OdeOptions opt = Options(integrator, dt);
  for (auto _ : state) {
    OdeEngine engine(exp, opt);
    RunSession session(exp, run, engine);
    benchmark::DoNotOptimize(session.Run());
  }
  std::filesystem::remove_all(run.out_dir);
}

BENCHMARK_CAPTURE(BM_OdeSimulate, euler_dt100ms, Integrator::kEuler, 0.1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeSimulate, rk4_dt100ms, Integrator::kRk4, 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeSimulate, dopri5_dt100ms, Integrator::kDopri5, 0.1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeSimulate, rk4_dt10ms, Integrator::kRk4, 0.01)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeSimulate, dopri5_dt10ms, Integrator::kDopri5, 0.01)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeRun, euler_dt100ms, Integrator::kEuler, 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeRun, rk4_dt100ms, Integrator::kRk4, 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdeRun, dopri5_dt100ms, Integrator::kDopri5, 0.1)
    ->Unit(benchmark::kMillisecond);

#ifdef ACC_ATTACK_BENCH_SUMO
// The same case on embedded SUMO (libsumo started and closed per iteration, as one CLI run).
void BM_SumoRun(benchmark::State& state) {
  const Experiment& exp = Case3();
  RunOptions run;
  run.out_dir = OutDir("sumo");
  for (auto _ : state) {
    auto sumo = MakeEmbeddedSumo();
    benchmark::DoNotOptimize(RunOnSumo(exp, *sumo, run));
  }
  std::filesystem::remove_all(run.out_dir);
}
BENCHMARK(BM_SumoRun)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
}  // namespace accattack

BENCHMARK_MAIN();
