#include "cli/engine_options.h"

#include "engine/ode/ode_engine.h"
#include "util/error.h"
#ifdef ACC_ATTACK_HAVE_SUMO
#include "engine/sumo/sumo_adapter.h"
#include "engine/sumo_module.h"
#endif

namespace accattack::cli {

EngineArgs EngineArgsOf(const StudyEngine& e) {
  EngineArgs a;
  a.engine = e.name;
  a.integrator = e.integrator;
  a.dt = e.dt;
  a.rtol = e.rtol;
  return a;
}

void AddEngineOptions(CLI::App* cmd, EngineArgs& a) {
  cmd->add_option("--engine", a.engine,
                  "sumo: embedded SUMO (libsumo) drives the humans; traci: the same over TraCI "
                  "against a sumo process; ode: the reference ODE engine (single-lane string on "
                  "one edge, all departing at t = 0)")
      ->check(CLI::IsMember({"sumo", "traci", "ode"}))
      ->capture_default_str();
  cmd->add_option("--integrator", a.integrator,
                  "--engine ode only: euler (SUMO's update, the default), rk4 (fixed step) or "
                  "dopri5 (adaptive Dormand-Prince 5(4))")
      ->check(CLI::IsMember({"euler", "rk4", "dopri5"}));
  cmd->add_option("--dt", a.dt,
                  "--engine ode only: sampling step [s] (euler and rk4 integrate with it); "
                  "default: the experiment's step-length");
  cmd->add_option("--rtol", a.rtol,
                  "--engine ode --integrator dopri5 only: relative (and absolute, in m and m/s) "
                  "tolerance; default 1e-8");
  cmd->add_flag("--gui", a.gui, "--engine traci only: start sumo-gui instead of sumo");
  cmd->add_option("--connect", a.connect,
                  "--engine traci only: attach to a running 'sumo --remote-port PORT' at "
                  "HOST:PORT instead of starting one");
  cmd->add_option("--client-order", a.client_order,
                  "--connect only: this client's execution order K (TraCI setOrder) when the "
                  "server was started with --num-clients N, e.g. beside a Veins/OMNeT++ or Python "
                  "client");
  cmd->add_flag("--sumo-warnings", a.sumo_warnings, "Show SUMO's own warnings");
  cmd->add_option("--read", a.read,
                  "How SUMO state is read each step: getters (one call per value; the faster "
                  "in-process: 12.6 s against 27.4 s for the freeway 900 s), subscriptions (one "
                  "batch; the fewer round trips over TraCI), or auto (getters embedded, "
                  "subscriptions over TraCI)")
      ->check(CLI::IsMember({"auto", "subscriptions", "getters"}))
      ->capture_default_str();
}

void ValidateEngineArgs(const EngineArgs& a) {
  const bool ode = a.engine == "ode";
  if (!ode) {
    for (const auto& [given, name] : {std::pair{a.integrator.has_value(), "--integrator"},
                                      std::pair{a.dt.has_value(), "--dt"},
                                      std::pair{a.rtol.has_value(), "--rtol"}}) {
      if (given) {
        throw InvalidInput(std::string(name) +
                           " applies to --engine ode only (SUMO steps with the experiment's "
                           "step-length)");
      }
    }
  } else if (a.sumo_warnings || a.read != "auto") {
    throw InvalidInput("--sumo-warnings and --read apply to --engine sumo/traci only");
  }
  if (a.engine != "traci" && (a.gui || !a.connect.empty())) {
    throw InvalidInput("--gui and --connect apply to --engine traci only");
  }
  if (a.client_order && a.connect.empty()) {
    throw InvalidInput("--client-order applies to --engine traci --connect HOST:PORT only (a "
                       "server acc-attack starts itself has no other client)");
  }
  if (!a.connect.empty()) {
    const auto colon = a.connect.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == a.connect.size() ||
        a.connect.find_first_not_of("0123456789", colon + 1) != std::string::npos) {
      throw InvalidInput("--connect " + a.connect + ": expected HOST:PORT, e.g. localhost:8813");
    }
  }
}

nlohmann::ordered_json RunWithEngine(const Experiment& exp, const EngineArgs& a, RunOptions opt) {
  ValidateEngineArgs(a);
  if (a.engine == "ode") {
    OdeOptions ode;
    if (a.integrator) ode.integrator = ParseIntegrator(*a.integrator);
    ode.dt = a.dt;
    ode.rtol = a.rtol;
    ode.Validate();
    return RunOnOde(exp, ode, opt);
  }
#ifdef ACC_ATTACK_HAVE_SUMO
  opt.simulator_warnings = a.sumo_warnings;
  opt.read_with_getters = a.read == "getters" || (a.read == "auto" && a.engine == "sumo");
  const SumoModule& module = LoadSumoModule();
  std::unique_ptr<SumoAdapter> sumo;
  if (a.engine == "traci") {
    sumo = module.make_traci(a.gui ? "sumo-gui" : "sumo");
    if (!a.connect.empty()) {
      const auto colon = a.connect.rfind(':');
      opt.connect = std::make_pair(a.connect.substr(0, colon), std::stoi(a.connect.substr(colon + 1)));
      opt.client_order = a.client_order;
    }
  } else {
    sumo = module.make_embedded();
  }
  return module.run(exp, *sumo, opt);
#else
  throw InvalidInput("--engine " + a.engine +
                     ": this acc-attack was built without SUMO (-DACC_ATTACK_WITH_SUMO=OFF): "
                     "install the Debian package sumo and rebuild, or use --engine ode");
#endif
}

}  // namespace accattack::cli
