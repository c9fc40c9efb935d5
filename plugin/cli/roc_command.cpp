// acc-attack roc SWEEP_DIR [--out DIR]: ROC curves of every detector of a finished sweep.
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "io/out_dir.h"
#include "report/roc.h"

namespace accattack::cli {

Command AddRocCommand(CLI::App& app) {
  struct Args {
    std::string dir;
    std::optional<std::string> out;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "roc",
      "ROC curves of the detectors of a finished sweep (a study with <detector>s and attack-free "
      "and attacked runs, e.g. <attackFiles> with attacks/baseline.xml): OUT/roc.csv, OUT/roc.md "
      "(AUC, true- and false-positive rate at the experiment's threshold) and, with gnuplot, "
      "OUT/roc_<detector>.png/.svg");
  cmd->add_option("sweep", args->dir, "Folder written by 'acc-attack sweep'")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output folder (default: SWEEP/roc)");
  AddForceFlag(cmd, args->force);
  return {cmd, [args]() {
            namespace fs = std::filesystem;
            const fs::path out = args->out ? fs::path(*args->out) : fs::path(args->dir) / "roc";
            const OutDirRules rules{{fs::path(args->dir) / "results.csv"}, args->force};
            CheckOutDir(out, OutKind::kRoc, rules);
            const auto roc = RocOfSweep(args->dir);
            const auto files = WriteRoc(roc, MakeOutDir(out, OutKind::kRoc, rules));
            std::cout << "wrote " << files.size() << " files to " << out.string() << " (" << roc.size()
                      << " detector x attack curves)\n";
            return 0;
          }};
}

}  // namespace accattack::cli
