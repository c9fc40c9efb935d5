// acc-attack: command-line entry point.
#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

#include "engine/run.h"
#include "engine/sumo/sumo_adapter.h"
#include "io/experiment.h"
#include "util/error.h"
#include "util/version.h"

namespace {

constexpr int kExitInvalidInput = 2;
constexpr int kExitSimulation = 3;

std::string JoinArgs(int argc, char** argv) {
  std::ostringstream ss;
  for (int i = 0; i < argc; ++i) ss << (i ? " " : "") << argv[i];
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace accattack;
  CLI::App app{"acc-attack: malicious-yet-stealthy sensor attacks on ACC vehicles in SUMO"};
  app.set_version_flag("--version", std::string("acc-attack ") + kVersion);
  app.require_subcommand(1);

  std::string experiment_path;
  std::string attacks_path;
  std::string out_dir = "out";
  std::optional<double> end;
  bool sumo_warnings = false;
  CLI::App* run = app.add_subcommand("run", "Run an experiment and write DIR/trajectories.csv, DIR/summary.json");
  run->add_option("experiment", experiment_path, "Experiment XML file")->required();
  run->add_option("--attacks", attacks_path, "Attack XML file replacing the experiment's <attacks>");
  run->add_option("--out", out_dir, "Output folder (replaced as a whole)")->capture_default_str();
  run->add_option("--end", end, "Simulated end time [s], overriding <sumo end>");
  run->add_flag("--sumo-warnings", sumo_warnings, "Show SUMO's own warnings");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*run) {
      std::optional<std::filesystem::path> override_attacks;
      if (!attacks_path.empty()) override_attacks = attacks_path;
      const Experiment exp = LoadExperiment(experiment_path, override_attacks);
      RunOptions opt;
      opt.out_dir = out_dir;
      opt.end_override = end;
      opt.simulator_warnings = sumo_warnings;
      opt.command_line = JoinArgs(argc, argv);
      auto sumo = MakeEmbeddedSumo();
      const auto summary = RunOnSumo(exp, *sumo, opt);
      std::cout << "wrote " << out_dir << "/summary.json: asv_mps=" << summary["asv_mps"].dump()
                << " fuel_mean_l=" << summary["fuel_mean_l"].dump()
                << " collisions=" << summary["collisions"].size() << "\n";
    }
  } catch (const InvalidInput& e) {
    std::cerr << "acc-attack: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const SimulationError& e) {
    std::cerr << "acc-attack: simulation failed: " << e.what() << "\n";
    return kExitSimulation;
  }
  return 0;
}
