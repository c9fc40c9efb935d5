#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "io/experiment.h"
#include "session/run_options.h"

namespace accattack {

class SumoAdapter;

// The SUMO engine is a shared module (libaccattack_sumo.so, plugin/engine/sumo and
// engine/sumo_engine.cpp): it alone links libsumo/libtraci, whose ~230 shared libraries
// (GDAL, FOX, Xerces, ...) cost about 0.2 s at start-up. The CLI loads it with dlopen the first
// time a command runs SUMO; check, table, plot, reproduce of finished runs and --engine ode
// never load it.
struct SumoModule {
  std::unique_ptr<SumoAdapter> (*make_embedded)();
  std::unique_ptr<SumoAdapter> (*make_traci)(const std::string& binary);
  nlohmann::ordered_json (*run)(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt);
};

// Loads the module once (then returns the same). Looks for $ACC_ATTACK_SUMO_MODULE, then
// libaccattack_sumo.so next to the running executable, then in ../lib/ from it, then next to
// the loaded libaccattack_core.so (an installed prefix whatever its lib folder, a program
// linking accattack::core). Throws SimulationError naming the paths tried and dlerror() when
// it cannot be loaded.
const SumoModule& LoadSumoModule();

}  // namespace accattack

// The module's one exported entry point.
extern "C" const accattack::SumoModule* accattack_sumo_module();
