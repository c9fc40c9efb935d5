#pragma once

#include <optional>
#include <string>

namespace accattack {

// The engine a run uses, as a command line, a study file or the Python API names it.
struct EngineArgs {
  std::string engine = "sumo";  // sumo (embedded libsumo) | traci (libtraci, sumo process) | ode
  std::optional<std::string> integrator;  // ode: euler | rk4 | dopri5
  std::optional<double> dt;               // ode: sampling step [s]
  std::optional<double> rtol;             // ode dopri5: tolerance
  bool gui = false;             // traci: start sumo-gui instead of sumo
  std::string gui_settings;     // traci --gui: sumo-gui's view settings file (--gui-settings-file)
  std::string connect;          // traci: HOST:PORT of a running `sumo --remote-port PORT`
  std::optional<int> client_order;  // traci --connect: setOrder(K) among several clients
  bool sumo_warnings = false;
  std::string read = "auto";  // sumo/traci: auto (getters embedded, subscriptions TraCI),
                              // getters or subscriptions
};

// Throws InvalidInput if options that belong to another engine were given, or a value is
// malformed (--connect HOST:PORT, an unknown engine or read mode).
void ValidateEngineArgs(const EngineArgs& args);

}  // namespace accattack
