#pragma once

#include <nlohmann/json.hpp>

#include "io/experiment.h"
#include "session/run_options.h"

namespace accattack {

class SumoAdapter;

// Runs the experiment with SUMO driving the humans and the ACC controllers driving the ACC
// vehicles (one step: read all vehicles, falsify, control, impose speeds, step). Writes the
// run folder atomically and returns summary.json. A collision is a result, not an error.
nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt);

}  // namespace accattack
