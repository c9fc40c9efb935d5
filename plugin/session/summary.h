#pragma once

#include <nlohmann/json.hpp>
#include <map>
#include <string>

#include "detect/detection.h"
#include "io/experiment.h"
#include "io/ssm_output.h"
#include "session/recorder.h"

namespace accattack {

struct RunInfo {
  std::string engine;       // "sumo", "ode", ...
  std::string command_line;
  double simulated_end = 0.0;  // [s]
  double simulated_begin = 0.0;  // [s]
  // Network runs: vehicles counted by each induction loop (distinct ids).
  std::map<std::string, long> detector_vehicles;
  std::string transport;  // SUMO: "embedded" (libsumo) or "traci" (libtraci)
  // Samples SUMO reported without a valid state (teleporting vehicles), not recorded.
  long invalid_samples_dropped = 0;
  // Vehicles named in the experiment or attack file that never departed.
  std::vector<VehicleMention> never_departed;
  // <safety> on SUMO: the conflicts of its SSM device (none: no device, e.g. the ODE engine or
  // a TraCI run attached to a running SUMO) and its file in the run folder ("" when none).
  std::optional<std::vector<SsmConflict>> ssm_conflicts;
  std::string ssm_file;
};

// summary.json of a finished run: metrics (pure functions of the recorded trajectory) plus
// what produced them. Keys are documented in the README ("Outputs"). "stealth" holds, per
// attacked ACC vehicle, analysis/measured_stealth.h's measurement of its attack (issue 3).
nlohmann::ordered_json BuildSummary(const Experiment& exp, const RunRecorder& rec,
                                    const RunInfo& info);

// summary.json of a run as RunSession::Finish returns it: BuildSummary, then the run's sensor
// noise, `detection`'s results (null: no detectors), MitigationSummary with <mitigation>, and
// the ODE engine's sampling step `step_s` [s].
nlohmann::ordered_json BuildRunSummary(const Experiment& exp, const RunRecorder& rec,
                                       const RunInfo& info, const DetectionMonitor* detection,
                                       double step_s);

// summary.json "mitigation" of a run with <mitigation> (docs/mitigation.md): the declaration,
// and over the ACC vehicles the switches, false switches (at a step the vehicle's attack was
// off), switches back, first switch and time in fallback; each switched vehicle's own; the
// fusion action's dead-reckoning drift against the truth.
nlohmann::ordered_json MitigationSummary(const Experiment& exp, const RunRecorder& rec);

// summary.json "safety" of a run with <safety> (docs/metrics.md#safety-measures): the
// thresholds, each ACC vehicle's min TTC (true and perceived), TET, TIT and max DRAC, the
// aggregates over the ACC vehicles, and SUMO's SSM conflicts (null without its device).
nlohmann::ordered_json SafetySummary(const SafetyThresholds& th, const RunRecorder& rec,
                                     const RunInfo& info);

// vehicles.csv: one row per vehicle (type, ACC/attacked, depart, arrival, travel time, fuel,
// distance, time loss).
std::string FormatVehiclesCsv(const RunRecorder& rec);

}  // namespace accattack
