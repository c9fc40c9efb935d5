// acc-attack table RUN_DIR... [--markdown]: compares finished runs side by side.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "report/run_table.h"

namespace accattack::cli {

Command AddTableCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    bool markdown = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "table", "Compare finished runs: ASV, fuel and change over the first run, collisions");
  cmd->add_option("runs", args->dirs, "Run folders (the first is the reference)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--markdown", args->markdown, "Print a Markdown table");
  return {cmd, [args]() {
            std::vector<std::filesystem::path> dirs(args->dirs.begin(), args->dirs.end());
            std::cout << FormatRunTable(ReadRunSummaries(dirs), args->markdown);
            return 0;
          }};
}

}  // namespace accattack::cli
