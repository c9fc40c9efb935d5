#pragma once

#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/run.h"
#include "io/experiment.h"
#include "io/recorder.h"
#include "io/run_dir.h"
#include "io/summary.h"
#include "detect/detection.h"

namespace accattack {

// One run, whatever engine moves the vehicles: the checks before it, its folder, its recorder
// and the rows it writes, its finish and its failure. An engine asks the session what to do
// (end, steps, which rows to write), hands it every sample and event it sees, and calls Finish
// or Fail; it never writes a file itself.
//
//   RunSession s(exp, opt, dt, "sumo");   // checks end, ASV window, step count
//   s.CheckProfiles(); s.CheckOutputFits(vehicles);
//   s.Open();                             // DIR.partial-<pid>/ and trajectories.csv
//   ... per sample: s.Record(row, k) ...
//   return s.Finish(info);                // summary.json, vehicles.csv, DIR renamed into place
class RunSession {
 public:
  // Throws InvalidInput for an --out that may not be written (io/out_dir.h: CheckOutDir), an
  // end that is not > 0, an ASV window past the end, or more than 1e9 steps of `step_s`.
  RunSession(const Experiment& exp, const RunOptions& opt, double step_s, std::string engine);

  const Experiment& experiment() const { return exp_; }
  const RunOptions& options() const { return opt_; }
  double end() const { return end_; }    // requested simulated end [s]
  double step() const { return step_; }  // [s]
  long steps() const { return steps_; }  // end / step

  // Speed profiles on (at most a million points of) the run's time grid: finite and >= 0.
  void CheckProfiles() const;
  // Refuses a run whose trajectory log would not fit on the output's file system
  // (`vehicles` estimated vehicles, about 120 bytes a row).
  void CheckOutputFits(double vehicles) const;

  // Creates the staging folder and the recorder (after the checks).
  void Open();
  const std::filesystem::path& staging() const { return dir_->staging(); }
  RunRecorder& recorder() { return *rec_; }

  // Throws Interrupted if SIGINT or SIGTERM arrived (util/interrupt.h): engines call it once a
  // step, so a run stops within one step.
  void ThrowIfInterrupted() const;

  // Records a sample taken at step k (it is written to trajectories.csv if the period and the
  // filter say so); counts braking harder than the vehicle's vType decel [m/s^2].
  void Record(const TrajectoryRow& row, long k, double decel_mps2);

  // The finish: summary.json and vehicles.csv, then DIR replaces any older DIR as a whole.
  nlohmann::ordered_json Finish(const RunInfo& info);
  // The failure of a run that had started stepping at simulated time t: the rows so far are
  // kept, summary.json says "complete": false with the reason ("interrupted" after SIGINT or
  // SIGTERM, also when the failure came from the signal, e.g. a TraCI server that died of the
  // same Ctrl-C), the folder is committed (beside a complete run of the same folder, never over
  // it), and the error is thrown again: Interrupted, InvalidInput, or else SimulationError, with
  // where the folder is.
  [[noreturn]] void Fail(const std::exception& e, double t, const RunInfo& info);

 private:
  const Experiment& exp_;
  RunOptions opt_;
  std::string engine_;
  double step_;
  double end_;
  long steps_;
  TrajectoryFilter filter_;
  long period_steps_;
  std::unique_ptr<StagedDir> dir_;
  std::unique_ptr<RunRecorder> rec_;
  std::unique_ptr<DetectionMonitor> detection_;  // with <detector>s
};

}  // namespace accattack
