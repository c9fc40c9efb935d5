// acc-attack run EXPERIMENT.xml [--attacks FILE] [--out DIR] [--end T]
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "engine/run.h"
#include "io/experiment.h"
#include "util/error.h"
#ifdef ACC_ATTACK_HAVE_SUMO
#include "engine/sumo/sumo_adapter.h"
#endif

namespace accattack::cli {

namespace {
struct RunArgs {
  std::string experiment;
  std::string attacks;
  std::string out_dir = "out";
  std::optional<double> end;
  bool sumo_warnings = false;
};
}  // namespace

Command AddRunCommand(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run", "Run an experiment; writes DIR/trajectories.csv and DIR/summary.json");
  run->add_option("experiment", args->experiment, "Experiment XML file")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--attacks", args->attacks,
                  "Attack XML file replacing the one named by the experiment's <attacks>")
      ->check(CLI::ExistingFile);
  run->add_option("--out", args->out_dir, "Output folder (replaced as a whole)")
      ->capture_default_str();
  run->add_option("--end", args->end, "Simulated end time [s], overriding <sumo end>");
  run->add_flag("--sumo-warnings", args->sumo_warnings, "Show SUMO's own warnings");

  return {run, [args, command_line]() {
            std::optional<std::filesystem::path> attacks;
            if (!args->attacks.empty()) attacks = args->attacks;
            const Experiment exp = LoadExperiment(args->experiment, attacks);
            RunOptions opt;
            opt.out_dir = args->out_dir;
            opt.end_override = args->end;
            opt.simulator_warnings = args->sumo_warnings;
            opt.command_line = command_line;
#ifdef ACC_ATTACK_HAVE_SUMO
            auto sumo = MakeEmbeddedSumo();
            const auto summary = RunOnSumo(exp, *sumo, opt);
#else
            throw InvalidInput(
                "this acc-attack was built without SUMO (-DACC_ATTACK_WITH_SUMO=OFF): "
                "install the Debian package sumo and rebuild");
            nlohmann::ordered_json summary;
#endif
            std::cout << "wrote " << args->out_dir << ": asv_mps=" << summary["asv_mps"].dump()
                      << " fuel_mean_l=" << summary["fuel_mean_l"].dump()
                      << " collisions=" << summary["collisions"].size() << "\n";
            return 0;
          }};
}

}  // namespace accattack::cli
