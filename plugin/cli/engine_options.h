#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "session/run_options.h"
#include "io/experiment.h"
#include "study/study.h"

namespace accattack::cli {

// The engine a command runs on, as chosen on its command line (run, reproduce, sweep).
struct EngineArgs {
  std::string engine = "sumo";  // sumo (embedded libsumo) | traci (libtraci, sumo process) | ode
  std::optional<std::string> integrator;
  std::optional<double> dt;
  std::optional<double> rtol;
  bool gui = false;             // traci: start sumo-gui instead of sumo
  std::string connect;          // traci: HOST:PORT of a running `sumo --remote-port PORT`
  std::optional<int> client_order;  // traci --connect: setOrder(K) among several clients
  bool sumo_warnings = false;
  std::string read = "auto";  // sumo/traci: auto (getters embedded, subscriptions TraCI) | ...
};

// Adds --engine, --integrator, --dt, --rtol, --gui, --connect, --client-order,
// --sumo-warnings, --read.
void AddEngineOptions(CLI::App* cmd, EngineArgs& args);

// Runs one experiment on the chosen engine; throws InvalidInput when options do not fit it.
nlohmann::ordered_json RunWithEngine(const Experiment& exp, const EngineArgs& args,
                                     RunOptions opt);

// The engine a study file names (<engine name integrator dt rtol>).
EngineArgs EngineArgsOf(const StudyEngine& e);

// Throws InvalidInput if options that belong to another engine were given.
void ValidateEngineArgs(const EngineArgs& args);

}  // namespace accattack::cli
