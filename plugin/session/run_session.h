#pragma once

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/engine.h"
#include "io/experiment.h"
#include "session/acc_stage.h"
#include "session/recorder.h"
#include "session/run_options.h"
#include "session/run_plan.h"
#include "session/run_sink.h"
#include "session/staged_output.h"
#include "session/summary.h"

namespace accattack {

// One run, whatever engine moves the vehicles (Drake's Simulator over a passive System). The
// session owns the loop: the checks before the run (each once), time, the stages of a step
// and the finish and failure paths. The engine only moves time and vehicles
// (engine/engine.h); the vehicle table and each vehicle's stages are VehicleStages
// (session/acc_stage.h); the sinks beside the loop (session/run_sink.h) write the folder,
// summary.json and print progress.
//
//   RunSession s(exp, opt, engine);  // every up-front check: nothing is written yet
//   s.Start();                       // DIR.partial-<pid>/, the engine starts, t0 is sensed
//   while (s.Step()) {}              // or AdvanceTo(t), or Observations()/Falsify()/Step()
//   s.Finish();                      // summary.json, vehicles.csv, DIR in place
// Run() is exactly that. One step (Sense, then Act):
//   engine.Advance -> collisions, departures (a slot each), teleports, arrivals
//   -> engine.Read(slots) -> per driven slot: sensor -> attack -> detectors -> decide -> law
//   -> actuator -> supervisor -> engine.Command -> record -> sinks (progress).
class RunSession final {
 public:
  // Throws InvalidInput for an end that is not > 0, an ASV window past the end, more than 1e9
  // steps, a speed profile that is negative or NaN on the run's grid, a trajectory log larger
  // than the free disk, and whatever the engine refuses for this run (Engine::CheckRun,
  // Engine::PlanAttacks).
  RunSession(const Experiment& exp, const RunOptions& opt, Engine& engine);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  const Experiment& experiment() const { return exp_; }
  double end() const { return plan_.end; }    // requested simulated end [s]
  double step() const { return plan_.step; }  // [s]
  long steps() const { return plan_.steps; }  // end / step

  // Creates the folder, starts the engine and senses the first step (t0). A failure before
  // the engine ran leaves no folder.
  void Start();
  // Acts on the sensed step (pipeline, commands, record) and, unless it was the last, senses
  // the next one. Returns false once the last step has been acted on.
  bool Step();
  // Steps until the sensed time reaches t [s] or the run's end.
  void AdvanceTo(double t);
  // Closes the engine, writes summary.json and vehicles.csv, puts DIR in place (after the
  // last Step; earlier: the run ends where it is). Returns summary.json.
  nlohmann::ordered_json Finish();
  // Start, AdvanceTo(end), Finish.
  nlohmann::ordered_json Run();

  // The stepping interface (closed-loop attacks, the Python API).
  double time() const { return t_; }  // the sensed instant [s]
  bool done() const { return done_; }
  // The ACC vehicles at the sensed instant, in id order.
  std::vector<StepObservation> Observations() const;
  // Offsets added to `vehicle`'s sensed spacing and relative speed at the next Step (a
  // closed-loop falsification; the vehicle counts as attacked then). Throws InvalidInput if it
  // is not an ACC vehicle in the run, or if the engine integrates between samples.
  void Falsify(const std::string& vehicle, NoiseDraw offsets);

 private:
  void CheckProfiles() const;
  void CheckProbes() const;
  void CheckStepLaws() const;
  template <class F>
  auto Guarded(F&& f) -> decltype(f());
  [[noreturn]] void Fail(const std::exception& e);
  void Sense();
  void Act();
  RunInfo Info(const EngineReport& report) const;

  const Experiment& exp_;
  RunOptions opt_;
  Engine& engine_;
  RunPlan plan_;
  StagedOutput output_;    // the folder (or SUMO's temporary one)
  VehicleStages stages_;   // the vehicle table and each vehicle's stages
  std::unique_ptr<RunRecorder> rec_;
  std::vector<std::unique_ptr<RunSink>> sinks_;  // beside the loop, in the order called
  long k_ = -1;        // the sensed step
  double t0_ = 0.0;    // simulation time before the first step [s]
  double t_ = 0.0;     // the sensed instant [s]
  bool started_ = false;
  bool stepping_ = false;  // the engine runs: a failure from now on keeps a partial folder
  bool done_ = false;
  bool finished_ = false;
};

}  // namespace accattack
