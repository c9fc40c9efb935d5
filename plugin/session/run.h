#pragma once

#include <nlohmann/json.hpp>

#include "engine/engine_args.h"
#include "io/experiment.h"
#include "session/run_options.h"

namespace accattack {

// One whole run of `exp` on the engine `engine` names (engine/engine_factory.h), recorded as
// `opt` says: MakeEngine, then RunSession::Run. Returns summary.json. Throws InvalidInput for
// bad input (before anything is written), SimulationError or Interrupted for a failed or
// stopped run (whose folder is kept, marked incomplete).
nlohmann::ordered_json RunExperiment(const Experiment& exp, const EngineArgs& engine,
                                     const RunOptions& opt);

}  // namespace accattack
