#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/experiment.h"
#include "io/recorder.h"

namespace accattack {

struct RunInfo {
  std::string engine;       // "sumo", "ode", ...
  std::string command_line;
  double simulated_end = 0.0;  // [s]
};

// summary.json of a finished run: metrics (pure functions of the recorded trajectory) plus
// what produced them. Keys are documented in the README ("Outputs"). "stealth" holds, per
// attacked ACC vehicle, analysis/measured_stealth.h's measurement of its attack (issue 3).
nlohmann::ordered_json BuildSummary(const Experiment& exp, const RunRecorder& rec,
                                    const RunInfo& info);

}  // namespace accattack
