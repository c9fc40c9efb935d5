#pragma once

#include <memory>
#include <string>

#include "engine/engine.h"
#include "engine/engine_args.h"
#include "io/experiment.h"

namespace accattack {

class SumoAdapter;

// The SUMO engine is a shared module (libaccattack_sumo.so, plugin/engine/sumo/): it alone
// links libsumo/libtraci, whose ~230 shared libraries (GDAL, FOX, Xerces, ...) cost about
// 0.2 s at start-up. The core loads it with dlopen the first time a run needs SUMO; check,
// table, plot, reproduce of finished runs and --engine ode never load it.
struct SumoModule {
  // The SUMO engine for `exp` over the transport `args` name (embedded or TraCI).
  std::unique_ptr<Engine> (*make_engine)(const Experiment& exp, const EngineArgs& args);
  std::unique_ptr<SumoAdapter> (*make_embedded)();
  std::unique_ptr<SumoAdapter> (*make_traci)(const std::string& binary);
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
