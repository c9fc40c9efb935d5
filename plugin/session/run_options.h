#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/experiment.h"
#include "model/observation.h"
#include "pipeline/sensor.h"
#include "session/recorder.h"

namespace accattack {

// One ACC vehicle at a step, for a stepping caller (closed-loop attack policies, the Python
// API): what its sensors truly see and what its controller was fed at the previous step.
struct StepObservation {
  std::string vehicle;
  Observation truth;           // true spacing and relative speed (before the sensor range)
  Observation last_perceived;  // what its controller was fed at the previous step
  bool has_last = false;       // false at its first step
};

// How one run is recorded (the engine's own options are engine/engine_args.h).
struct RunOptions {
  // Receives trajectories.csv, summary.json and vehicles.csv (replaced as a whole). Empty: no
  // folder and no file; the run is kept in memory and Finish returns summary.json.
  std::filesystem::path out_dir;
  bool force = false;                  // --force: out_dir may be the current folder (io/out_dir.h)
  std::optional<double> end_override;  // --end [s]
  std::string command_line;            // recorded in summary.json
  // Overrides of the experiment's <output> (command line --trajectories/--trajectory-period).
  std::optional<TrajectoryFilter> trajectories;
  std::optional<double> trajectory_period;
  // A progress line on stderr when it is a terminal (simulated time, vehicles, real-time factor).
  bool progress = false;
  // Every recorded sample and its step index, as it is recorded (tests, in-memory studies).
  std::function<void(const TrajectoryRow&, long k)> on_row;
};

}  // namespace accattack
