#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace accattack::cli {

// A subcommand and what to do when it was chosen. The action returns the exit code and may
// throw InvalidInput (exit 2) or SimulationError (exit 3); main() maps those.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> action;
};

// --force of every command with --out (io/out_dir.h): --out may then be (or hold) the current
// folder. It never lets --out be /, the home folder, a folder holding the command's inputs, or
// a folder acc-attack did not make.
inline void AddForceFlag(CLI::App* cmd, bool& force) {
  cmd->add_flag("--force", force,
                "Let --out be (or hold) the current folder (never /, the home folder, a folder "
                "holding the inputs, or one acc-attack did not make)");
}

// Each subcommand lives in its own cli/<name>_command.cpp and registers itself here
// (explicitly, from main(): no self-registering statics).
Command AddRunCommand(CLI::App& app, const std::string& command_line);
Command AddCheckCommand(CLI::App& app, const std::string& command_line);
Command AddTableCommand(CLI::App& app);
Command AddPlotCommand(CLI::App& app);
Command AddReproduceCommand(CLI::App& app, const std::string& command_line);
Command AddSweepCommand(CLI::App& app, const std::string& command_line);
Command AddOptimizeCommand(CLI::App& app, const std::string& command_line);
Command AddDatasetCommand(CLI::App& app, const std::string& command_line);
Command AddRocCommand(CLI::App& app);
Command AddSynthesizeCommand(CLI::App& app, const std::string& command_line);

}  // namespace accattack::cli
