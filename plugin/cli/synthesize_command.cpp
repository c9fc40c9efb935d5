// acc-attack synthesize STUDY.xml --out DIR [--jobs N] [--resume] [--no-progress]
// The most damaging attack that named detectors do not see (issue 21): the study's <synthesize>
// names the damage, the detector sets to evade, the training and held-out noise seeds and the
// budget; the decision variables are the study's <parameter> ranges. Searches run on the ODE
// engine (euler), forked --jobs at a time (and dealt over MPI ranks under mpirun); the best
// attacks are validated on the held-out seeds and confirmed on SUMO.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "report/figures.h"
#include "study/study.h"
#include "study/sweep.h"
#include "study/synthesis.h"
#include "util/error.h"

namespace accattack::cli {

namespace {
struct SynthesizeArgs {
  std::string study;
  std::string out_dir;
  int jobs = 1;
  bool resume = false;
  bool no_progress = false;
  bool force = false;
};
}  // namespace

Command AddSynthesizeCommand(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<SynthesizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synthesize",
      "Search the study's parameters for the most damaging attack that the <synthesize> targets' "
      "detectors do not see (in C or D at every profile time, no collision, each evaded detector's "
      "statistic below threshold x (1 - margin) on every training noise seed): NLopt on the ODE "
      "engine, validated on held-out seeds, confirmed on SUMO. Writes DIR/best.xml, frontier.csv, "
      "frontier.png/svg, evaluations.csv, report.md and targets/<id>/best.xml. Exit 1 when a "
      "target is infeasible" +
          std::string(BuiltWithMpi() ? "" : " (this build has no MPI: --jobs only)"));
  cmd->add_option("study", args->study, "Study XML file with a <synthesize> element")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output folder")->required();
  cmd->add_option("--jobs,-j", args->jobs, "Searches run at a time (forked processes, per MPI rank)")
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "Continue in --out: skip the searches recorded in searches.d/, redo the others");
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on a terminal");
  AddForceFlag(cmd, args->force);
  return {cmd, [args, command_line]() {
            const Study study = LoadStudy(args->study);
            FindGnuplot();  // say what to install before hours of search
            SynthesisOptions opt;
            opt.out_dir = args->out_dir;
            opt.jobs = args->jobs;
            opt.resume = args->resume;
            opt.progress = !args->no_progress;
            opt.force = args->force;
            opt.command_line = command_line;
            const SynthesisReport r = Synthesize(study, opt, RunInMemory);
            if (!r.root) return 0;
            RenderGnuplot(opt.out_dir / "frontier", FrontierPlot(r, opt.out_dir / "frontier.dat"));
            for (const auto& t : r.targets) {
              std::cout << "target " << t.key << ": ";
              if (!t.feasible) {
                std::cout << "infeasible (no attack met the constraints in " << t.evaluations
                          << " evaluations)\n";
                continue;
              }
              std::cout << "ASV " << FormatNumber(t.train_ode.asv_mps) << " m/s (training seeds, ODE)";
              if (!t.held_out_ode.seeds.empty()) {
                std::cout << ", " << FormatNumber(t.held_out_ode.asv_mps) << " (held-out)";
              }
              if (!t.train_sumo.seeds.empty() || std::isfinite(t.train_sumo.asv_mps)) {
                std::cout << ", " << FormatNumber(t.train_sumo.asv_mps) << " (SUMO)";
              }
              if (t.train_ode.safety.runs > 0) {  // <safety>: the capped min TTC and TET (training, ODE)
                std::cout << "; min TTC " << FormatNumber(t.train_ode.safety.min_ttc_s) << " s, TET "
                          << FormatNumber(t.train_ode.safety.tet_s) << " s";
              }
              std::cout << " -> " << t.attack_file.string() << "\n";
            }
            std::cout << "wrote " << (opt.out_dir / "report.md").string() << ", frontier.csv, frontier.png";
            if (!r.best_target.empty()) std::cout << ", best.xml (target " << r.best_target << ")";
            std::cout << " (" << r.searches << " searches, " << r.skipped << " already done";
            if (r.ranks > 1) std::cout << ", " << r.ranks << " MPI ranks";
            std::cout << ")\n";
            if (!r.infeasible.empty()) {
              std::string list;
              for (const auto& id : r.infeasible) list += (list.empty() ? "" : ", ") + id;
              std::cout << "infeasible: " << list << ": no attack evaluated met the constraints; "
                        << "this is not a result (see report.md)\n";
              return 1;
            }
            return 0;
          }};
}

}  // namespace accattack::cli
