// acc-attack: command-line entry point. Subcommands live in cli/<name>_command.cpp.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "util/error.h"
#include "util/interrupt.h"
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
  // A TraCI peer that dies must surface as an error from the socket write, not kill us.
  std::signal(SIGPIPE, SIG_IGN);
  // Ctrl-C and SIGTERM stop a run within one step and keep what it did (util/interrupt.h).
  InstallInterruptHandlers();
  CLI::App app{"acc-attack: malicious-yet-stealthy sensor attacks on ACC vehicles in SUMO"};
  app.set_version_flag("--version", std::string("acc-attack ") + kVersion);
  app.require_subcommand(1);
  const std::string command_line = JoinArgs(argc, argv);

  std::vector<cli::Command> commands;
  commands.push_back(cli::AddRunCommand(app, command_line));
  commands.push_back(cli::AddCheckCommand(app, command_line));
  commands.push_back(cli::AddTableCommand(app));
  commands.push_back(cli::AddPlotCommand(app));
  commands.push_back(cli::AddReproduceCommand(app, command_line));
  commands.push_back(cli::AddSweepCommand(app, command_line));
  commands.push_back(cli::AddOptimizeCommand(app, command_line));
  commands.push_back(cli::AddSynthesizeCommand(app, command_line));
  commands.push_back(cli::AddDatasetCommand(app, command_line));
  commands.push_back(cli::AddRocCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other parse error is bad input: exit 2, as any other.
    return app.exit(e) == 0 ? 0 : kExitInvalidInput;
  }
  try {
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.action();
    }
  } catch (const Interrupted& e) {
    std::cerr << "acc-attack: " << e.what() << "\n";
    return e.exit_code();
  } catch (const InvalidInput& e) {
    std::cerr << "acc-attack: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const SimulationError& e) {
    std::cerr << "acc-attack: simulation failed: " << e.what() << "\n";
    return kExitSimulation;
  } catch (const std::filesystem::filesystem_error& e) {
    // Last resort (the commands check their paths up front): a path that cannot be used.
    std::cerr << "acc-attack: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    // Last resort: never an abort.
    std::cerr << "acc-attack: failed: " << e.what() << "\n";
    return kExitSimulation;
  }
  return 1;
}
