// acc-attack dataset STUDY.xml --out DIR [--jobs N] [--resume] [--gzip]: runs a study (as sweep,
// also under mpirun) with every run kept, then writes the ACC vehicles' labelled samples
// (DIR/samples.csv[.gz]) and DIR/manifest.json (columns, runs, split by run).
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/engine_options.h"
#include "session/run.h"
#include "study/dataset.h"
#include "study/study.h"
#include "study/sweep.h"
#include "util/error.h"

namespace accattack::cli {

Command AddDatasetCommand(CLI::App& app, const std::string& command_line) {
  struct Args {
    std::string study;
    std::string out_dir;
    int jobs = 1;
    bool resume = false;
    bool gzip = false;
    bool no_progress = false;
    bool force = false;
    double test_fraction = 0.25;
    long split_seed = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "dataset",
      "Run a study (as 'sweep', every run kept) and write the ACC vehicles' labelled samples: "
      "DIR/samples.csv (true and perceived spacing and relative speed, speed, acceleration, label = "
      "attack active, attack id, type, in the stealthy set, detector alarms) and DIR/manifest.json "
      "(columns with units, every run's parameters and seeds, a train/test split by run)");
  cmd->add_option("study", args->study, "Study XML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output folder (samples, manifest, results.csv, runs/)")->required();
  cmd->add_option("--jobs,-j", args->jobs, "Worker processes (per MPI rank)")->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Continue in --out: skip the runs already recorded");
  cmd->add_flag("--gzip", args->gzip, "Write samples.csv.gz instead of samples.csv");
  cmd->add_option("--test-fraction", args->test_fraction, "Share of runs in the test split")
      ->capture_default_str();
  cmd->add_option("--split-seed", args->split_seed, "Seed of the split's draw")->capture_default_str();
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on a terminal");
  AddForceFlag(cmd, args->force);
  return {cmd, [args, command_line]() {
            const Study study = LoadStudy(args->study);
            const EngineArgs engine = EngineArgsOf(study.engine);
            ValidateEngineArgs(engine);
            DatasetOptions dopt;
            dopt.gzip = args->gzip;
            dopt.test_fraction = args->test_fraction;
            dopt.split_seed = args->split_seed;
            if (!(dopt.test_fraction > 0.0 && dopt.test_fraction < 1.0)) {
              throw InvalidInput("--test-fraction " + FormatNumber(dopt.test_fraction) +
                                 ": expected a share in (0, 1)");
            }
            SweepOptions opt;
            opt.out_dir = args->out_dir;
            opt.kind = OutKind::kDataset;
            opt.force = args->force;
            opt.jobs = args->jobs;
            opt.resume = args->resume;
            opt.keep_runs = true;
            opt.progress = !args->no_progress;
            opt.command_line = command_line;
            const SweepReport r = RunSweep(study, opt, [&engine](const Experiment& exp, const RunOptions& ro) {
              return RunExperiment(exp, engine, ro);
            });
            if (!r.root) return 0;
            if (r.failed > 0) {
              throw SimulationError(std::to_string(r.failed) + " of " + std::to_string(r.total) +
                                    " runs failed (see " + (opt.out_dir / "results.csv").string() +
                                    "); no dataset written: fix them and rerun with --resume");
            }
            const DatasetReport d = WriteDataset(study, opt.out_dir, dopt);
            std::cout << "wrote " << d.samples_file.string() << ": " << d.samples << " samples ("
                      << d.attacked << " attacked) of " << d.runs << " runs, " << d.test_runs
                      << " of them in the test split; " << d.manifest_file.string() << "\n";
            return 0;
          }};
}

}  // namespace accattack::cli
