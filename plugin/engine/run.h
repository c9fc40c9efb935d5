#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>
#include <string>

#include <nlohmann/json.hpp>

#include "detect/noise.h"
#include "io/experiment.h"
#include "model/observation.h"

namespace accattack {

// One ACC vehicle at a step, for a step hook (closed-loop attack policies, the Python API).
struct StepObservation {
  std::string vehicle;
  Observation truth;           // true spacing and relative speed (before the sensor range)
  Observation last_perceived;  // what its controller was fed at the previous step
  bool has_last = false;       // false at its first step
};
// Called once per acting step with the ACC vehicles' observations at time t; it may set, per
// vehicle, offsets (ds, ddv) added to the sensed spacing and relative speed at this step (the
// falsification of a closed-loop attack: the vehicle counts as attacked at this step).
using StepHook = std::function<void(double t, const std::vector<StepObservation>& observations,
                                    std::map<std::string, NoiseDraw>& falsify)>;

struct RunOptions {
  std::filesystem::path out_dir;       // receives trajectories.csv and summary.json
  bool force = false;                  // --force: out_dir may be the current folder (io/out_dir.h)
  std::optional<double> end_override;  // --end [s]
  bool simulator_warnings = false;     // let SUMO print its warnings
  std::string command_line;            // recorded in summary.json
  // Overrides of the experiment's <output> (command line --trajectories/--trajectory-period).
  std::optional<TrajectoryFilter> trajectories;
  std::optional<double> trajectory_period;
  // SUMO engine: how per-step state is read (subscriptions unless benchmarking).
  bool read_with_getters = false;
  // SUMO engine: a progress line on stderr (simulated time, vehicles, real-time factor).
  bool progress = false;
  // SUMO engine over TraCI: attach to a running server instead of starting one.
  std::optional<std::pair<std::string, int>> connect;
  // With connect: this client's order among several TraCI clients (Simulation::setOrder).
  std::optional<int> client_order;
  // SUMO engine: the step hook (none: the attacks of the experiment only).
  StepHook step_hook;
};

class SumoAdapter;

// Runs the experiment with SUMO driving the humans and the ACC controllers driving the ACC
// vehicles (one step: read all vehicles, falsify, control, impose speeds, step). Writes the
// run folder atomically and returns summary.json. A collision is a result, not an error.
nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt);

}  // namespace accattack
