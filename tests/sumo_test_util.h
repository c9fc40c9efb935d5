#pragma once

// Runs on the SUMO engine from tests that link the SUMO module directly (no dlopen).
#include <memory>

#include <nlohmann/json.hpp>

#include "engine/sumo/sumo_adapter.h"
#include "engine/sumo/sumo_engine.h"
#include "io/experiment.h"
#include "session/run_options.h"
#include "session/run_session.h"

namespace accattack::testing {

// A whole run over `sumo` (subscriptions unless `options` say getters).
inline nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo,
                                        const RunOptions& opt, SumoEngineOptions options = {}) {
  SumoEngine engine(exp, sumo, options);
  RunSession session(exp, opt, engine);
  return session.Run();
}

}  // namespace accattack::testing
