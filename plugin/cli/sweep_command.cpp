// acc-attack sweep STUDY.xml --out DIR [--jobs N] [--resume] [--keep-runs] [--no-progress]
// Under mpirun (built with MPI) the runs are spread over the ranks; rank 0 writes results.csv.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/engine_options.h"
#include "session/run.h"
#include "study/study.h"
#include "study/sweep.h"
#include "util/error.h"

namespace accattack::cli {

namespace {
struct SweepArgs {
  std::string study;
  std::string out_dir;
  int jobs = 1;
  bool resume = false;
  bool keep_runs = false;
  bool no_progress = false;
  bool force = false;
};
}  // namespace

Command AddSweepCommand(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run every combination of a study's grid (parameters x penetration x attacked share x seeds); "
      "writes DIR/results.csv, one row per run. Under 'mpirun -np N' the runs are spread over the "
      "ranks" +
          std::string(BuiltWithMpi() ? "" : " (this build has no MPI: --jobs only)"));
  cmd->add_option("study", args->study, "Study XML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output folder (results.csv, runs.d/, study-grid.txt)")->required();
  cmd->add_option("--jobs,-j", args->jobs, "Worker processes (per MPI rank), one run each at a time")
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "Continue a sweep in --out: skip the runs recorded in runs.d/, redo the others");
  cmd->add_flag("--keep-runs", args->keep_runs,
                "Keep every run's folder (trajectories.csv, summary.json, vehicles.csv) in DIR/runs/<run>/");
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on a terminal");
  AddForceFlag(cmd, args->force);

  return {cmd, [args, command_line]() {
            const Study study = LoadStudy(args->study);
            const EngineArgs engine = EngineArgsOf(study.engine);
            ValidateEngineArgs(engine);
            SweepOptions opt;
            opt.out_dir = args->out_dir;
            opt.force = args->force;
            opt.jobs = args->jobs;
            opt.resume = args->resume;
            opt.keep_runs = args->keep_runs;
            opt.progress = !args->no_progress;
            opt.command_line = command_line;
            const SweepReport r = RunSweep(study, opt, [&engine](const Experiment& exp, const RunOptions& ro) {
              return RunExperiment(exp, engine, ro);
            });
            if (!r.root) return 0;
            std::cout << "wrote " << (opt.out_dir / "results.csv").string() << ": " << r.total << " runs ("
                      << r.skipped << " already done, " << r.ran << " run now";
            if (r.ranks > 1) std::cout << " on " << r.ranks << " MPI ranks";
            std::cout << "), " << r.failed << " failed\n";
            return 0;
          }};
}

}  // namespace accattack::cli
