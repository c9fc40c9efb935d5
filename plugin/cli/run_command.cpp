// acc-attack run EXPERIMENT.xml [--attacks FILE] [--out DIR] [--end T]
//                [--engine sumo|ode] [--integrator euler|rk4|dopri5] [--dt STEP] [--rtol R]
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "engine/ode/ode_engine.h"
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
  std::string engine = "sumo";
  std::optional<std::string> integrator;
  std::optional<double> dt;
  std::optional<double> rtol;
};

nlohmann::ordered_json RunSumo(const Experiment& exp, const RunOptions& opt) {
#ifdef ACC_ATTACK_HAVE_SUMO
  auto sumo = MakeEmbeddedSumo();
  return RunOnSumo(exp, *sumo, opt);
#else
  (void)exp;
  (void)opt;
  throw InvalidInput(
      "--engine sumo: this acc-attack was built without SUMO (-DACC_ATTACK_WITH_SUMO=OFF): "
      "install the Debian package sumo and rebuild, or run the reference ODE engine with "
      "--engine ode");
#endif
}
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
  run->add_option("--engine", args->engine,
                  "sumo: embedded SUMO drives the humans; ode: the reference ODE engine "
                  "(single-lane string on one edge, all departing at t = 0)")
      ->check(CLI::IsMember({"sumo", "ode"}))
      ->capture_default_str();
  run->add_option("--integrator", args->integrator,
                  "--engine ode only: euler (SUMO's update, the default), rk4 (fixed step) or "
                  "dopri5 (adaptive Dormand-Prince 5(4))")
      ->check(CLI::IsMember({"euler", "rk4", "dopri5"}));
  run->add_option("--dt", args->dt,
                  "--engine ode only: sampling step [s] (euler and rk4 integrate with it); "
                  "default: the experiment's step-length");
  run->add_option("--rtol", args->rtol,
                  "--engine ode --integrator dopri5 only: relative (and absolute, in m and m/s) "
                  "tolerance; default 1e-8");

  return {run, [args, command_line]() {
            std::optional<std::filesystem::path> attacks;
            if (!args->attacks.empty()) attacks = args->attacks;
            const bool ode = args->engine == "ode";
            if (!ode) {
              for (const auto& [given, name] :
                   {std::pair{args->integrator.has_value(), "--integrator"},
                    std::pair{args->dt.has_value(), "--dt"},
                    std::pair{args->rtol.has_value(), "--rtol"}}) {
                if (given) {
                  throw InvalidInput(std::string(name) + " applies to --engine ode only (SUMO "
                                     "steps with the experiment's step-length)");
                }
              }
            } else if (args->sumo_warnings) {
              throw InvalidInput("--sumo-warnings applies to --engine sumo only");
            }
            OdeOptions ode_opt;
            if (ode) {
              if (args->integrator) ode_opt.integrator = ParseIntegrator(*args->integrator);
              ode_opt.dt = args->dt;
              ode_opt.rtol = args->rtol;
              ode_opt.Validate();
            }
            const Experiment exp = LoadExperiment(args->experiment, attacks);
            RunOptions opt;
            opt.out_dir = args->out_dir;
            opt.end_override = args->end;
            opt.simulator_warnings = args->sumo_warnings;
            opt.command_line = command_line;
            const nlohmann::ordered_json summary =
                ode ? RunOnOde(exp, ode_opt, opt) : RunSumo(exp, opt);
            std::cout << "wrote " << args->out_dir << ": asv_mps=" << summary["asv_mps"].dump()
                      << " fuel_mean_l=" << summary["fuel_mean_l"].dump()
                      << " collisions=" << summary["collisions"].size() << "\n";
            return 0;
          }};
}

}  // namespace accattack::cli
