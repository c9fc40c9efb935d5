#include "session/run_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "io/out_dir.h"
#include "io/ssm_output.h"
#include "session/progress_sink.h"
#include "session/summary_sink.h"
#include "util/error.h"
#include "util/file_status.h"
#include "util/interrupt.h"

namespace accattack {

namespace {
std::string Num(double x) { return FormatNumber(x); }

// --out before anything else: a folder acc-attack did not make is never replaced.
RunOptions CheckedOptions(const Experiment& exp, RunOptions opt) {
  if (!opt.out_dir.empty()) {
    opt.out_dir = CheckOutDir(opt.out_dir, OutKind::kRun, {ExperimentInputs(exp), opt.force});
  }
  opt.Validate(exp.end);
  return opt;
}

// The run's grid and recording (the options are valid: CheckedOptions); throws InvalidInput for
// an ASV window past the end or more than 1e9 steps.
RunPlan MakePlan(const Experiment& exp, const RunOptions& opt, double step) {
  RunPlan p;
  p.step = step;
  p.end = opt.end_override.value_or(exp.end);  // in range: RunOptions::Validate
  if (exp.metrics && exp.metrics->asv_end > p.end + 1e-9) {
    throw InvalidInput(exp.metrics->where + ": asvEnd=" + Num(exp.metrics->asv_end) +
                       " is after the end of the run (" + Num(p.end) + " s)");
  }
  p.steps = std::lround(p.end / step);
  // Up-front checks, so that no hour of work is lost to a value found late.
  if (p.steps > kMaxRunSteps) {
    throw InvalidInput("end " + Num(p.end) + " s at step-length " + Num(step) + " s is " +
                       Num(static_cast<double>(p.steps)) + " steps; more than 1e9 steps is refused");
  }
  p.filter = opt.trajectories.value_or(exp.output.trajectories);
  const double period = opt.trajectory_period.value_or(exp.output.period);
  p.period_steps = period > 0.0 ? std::max(1L, std::lround(period / step)) : 1;
  return p;
}
}  // namespace

RunSession::RunSession(const Experiment& exp, const RunOptions& opt, Engine& engine)
    : exp_(exp),
      opt_(CheckedOptions(exp, opt)),
      engine_(engine),
      plan_(MakePlan(exp, opt_, engine.StepLength())),
      output_(opt_.out_dir),
      stages_(exp, plan_, engine, opt_.on_row) {
  engine_.CheckRun(plan_.end);
  stages_.PlanAttacks(plan_.end);
  output_.CheckFits(plan_.filter, engine_.VehicleEstimate(), plan_.steps, plan_.period_steps);
  CheckProfiles();
  CheckProbes();
  stages_.CheckMitigation();
  CheckStepLaws();
}

RunSession::~RunSession() = default;

// A discrete-time law (SUMO's CACC: gains per step) runs at the step it was declared for.
void RunSession::CheckStepLaws() const {
  for (const auto& [id, spec] : exp_.controllers) {
    const double law_step = spec.controller->law().StepLength();
    if (spec.controller->law().CapsSpeed() && !engine_.ObeysCommands()) {
      throw InvalidInput(spec.where + ": controller '" + id + "' (" + spec.model +
                         ") has sumoSemantics=\"true\": SUMO's safe-speed override caps the "
                         "speed once per step, which an engine integrating between samples "
                         "cannot apply (use the ODE engine's euler integrator or SUMO)");
    }
    if (law_step > 0.0 && std::abs(law_step - plan_.step) > 1e-9 * law_step) {
      throw InvalidInput(spec.where + ": controller '" + id + "' (" + spec.model +
                         ") has per-step gains for step-length " + Num(law_step) +
                         " s, but this run steps at " + Num(plan_.step) +
                         " s (use the experiment's step, not --dt)");
    }
  }
}

void RunSession::CheckProfiles() const {
  // Act checks every step again.
  const long stride = std::max(1L, plan_.steps / 1000000);
  for (const auto& p : exp_.profiles) {
    for (long k = 1; k <= plan_.steps + 1; k += stride) p.SpeedAt(static_cast<double>(k) * plan_.step);
  }
}

// The probe commands speeds once per step: an engine integrating between samples cannot apply it.
void RunSession::CheckProbes() const {
  if (exp_.probes.empty() || engine_.ObeysCommands()) return;
  throw InvalidInput(exp_.probes.front().where + ": <probe> commands the vehicle's speed every "
                     "step, which an engine integrating between samples cannot apply (use the "
                     "ODE engine's euler integrator or SUMO)");
}

template <class F>
auto RunSession::Guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    if (!stepping_) throw;  // nothing ran: no folder is left (the staging folder is removed)
    Fail(e);
  }
}

void RunSession::Start() {
  if (started_) throw SimulationError("RunSession::Start called twice");
  started_ = true;
  if (opt_.progress && StderrIsTerminal()) sinks_.push_back(std::make_unique<ProgressSink>());
  output_.Open();
  if (output_.staged()) {
    sinks_.push_back(std::make_unique<SummarySink>(exp_, output_, opt_.command_line));
  }
  std::vector<std::string> alarm_columns;
  for (const auto& d : exp_.detectors) alarm_columns.push_back(d.id);
  rec_ = std::make_unique<RunRecorder>(output_.TrajectoriesPath(), exp_.fuel, alarm_columns,
                                       exp_.mitigation.has_value(), exp_.safety);
  stages_.Open(*rec_);
  // Full speed series only for the ASV vehicles (memory stays flat in run length otherwise).
  rec_->KeepSeriesOnlyFor(exp_.metrics ? exp_.metrics->asv_vehicles : std::vector<std::string>{});
  engine_.SetStageLaw(&stages_);
  engine_.Start(output_.sumo_outputs(), plan_.end);
  InstallInterruptHandlers();  // SUMO installs its own when it starts
  stepping_ = true;
  t0_ = t_ = Guarded([&] { return engine_.StartTime(); });
  Guarded([&] { Sense(); });
}

bool RunSession::Step() {
  if (!started_) Start();
  if (done_) return false;
  return Guarded([&] {
    Act();
    if (done_) return false;
    Sense();
    return true;
  });
}

void RunSession::AdvanceTo(double t) {
  if (!started_) Start();
  const double eps = 1e-9 * plan_.step;
  // At the run's end the last sensed step is acted on too (recorded, not commanded).
  while (!done_ && (t_ < t - eps || (k_ == plan_.steps && t >= t_ - eps))) Step();
}

nlohmann::ordered_json RunSession::Run() {
  Start();
  AdvanceTo(plan_.end);
  return Finish();
}

// ---------------------------------------------------------------------------------------------
// One step: Sense (the engine moves, events, read), then Act (the stages of every vehicle,
// then the sinks).

void RunSession::Sense() {
  if (const int sig = PendingSignal()) throw Interrupted(sig);
  engine_.Advance();  // step k: departures and movement up to time t0 + k*dt
  ++k_;
  t_ = t0_ + static_cast<double>(k_) * plan_.step;
  stages_.ApplyEvents(k_, t_, engine_.Events());
  stages_.Read();
}

void RunSession::Act() {
  const bool apply = k_ < plan_.steps;  // the last sample is recorded, not acted on
  stages_.Act(apply, plan_.RowsAt(k_));
  const StepReport report{k_, plan_.steps, t0_, t_, stages_.vehicles()};
  for (const auto& sink : sinks_) sink->OnStep(report);
  if (!apply) done_ = true;
}

// ---------------------------------------------------------------------------------------------
// The stepping interface.

std::vector<StepObservation> RunSession::Observations() const {
  if (done_) return {};
  return stages_.Observations();
}

void RunSession::Falsify(const std::string& vehicle, NoiseDraw offsets) {
  if (!started_ || done_) throw InvalidInput("falsify '" + vehicle + "': the run is not stepping");
  if (!engine_.ObeysCommands()) {
    throw InvalidInput("falsify '" + vehicle + "': the " + std::string(engine_.Name()) +
                       " engine integrates between samples, where a per-step offset does not "
                       "reach the dynamics (use the ODE engine's euler integrator or SUMO)");
  }
  stages_.Falsify(vehicle, offsets);
}

// ---------------------------------------------------------------------------------------------
// The finish and the failure.

RunInfo RunSession::Info(const EngineReport& report) const {
  RunInfo info;
  info.engine = engine_.Name();
  info.transport = report.transport;
  info.command_line = opt_.command_line;
  info.simulated_begin = t0_;
  info.simulated_end = t_;
  info.detector_vehicles = report.detector_vehicles;
  info.invalid_samples_dropped = stages_.invalid_samples();
  // Named vehicles that never departed (an attack on them never ran): warned and reported.
  std::set<std::string> reported;
  for (const auto& m : exp_.mentions) {
    if (rec_->vehicles().count(m.vehicle) || !reported.insert(m.vehicle).second) continue;
    info.never_departed.push_back(m);
    std::fprintf(stderr, "acc-attack: warning: %s: vehicle '%s' never departed in the run\n",
                 m.where.c_str(), m.vehicle.c_str());
  }
  return info;
}

nlohmann::ordered_json RunSession::Finish() {
  if (!started_) throw SimulationError("RunSession::Finish before Start");
  if (finished_) throw SimulationError("RunSession::Finish called twice");
  finished_ = true;
  const EngineReport report = Guarded([&] {
    engine_.Close();
    return engine_.Report();
  });
  stages_.FinishAll();
  rec_->Close();
  RunInfo info = Info(report);
  if (!report.ssm_file.empty()) {  // SUMO's SSM device wrote it at Close
    // SUMO opens the file when it builds the first device: none if no ACC vehicle departed.
    info.ssm_conflicts = Guarded([&] {
      return PathExists(report.ssm_file) ? ReadSsmOutput(report.ssm_file)
                                         : std::vector<SsmConflict>{};
    });
    if (output_.staged() && PathExists(report.ssm_file)) {
      info.ssm_file = "sumo/" + report.ssm_file.filename().string();
    }
  }
  const nlohmann::ordered_json summary =
      BuildRunSummary(exp_, *rec_, info, stages_.detection(), plan_.step);
  for (const auto& sink : sinks_) sink->OnFinish(summary, *rec_);
  return summary;
}

void RunSession::Fail(const std::exception& e) {
  // A failure mid-run (engine error, lost TraCI connection, bad profile value): keep the rows
  // written so far and mark the folder incomplete, so no one mistakes it for a finished run.
  const bool bad_input = dynamic_cast<const InvalidInput*>(&e) != nullptr;
  const int sig = PendingSignal();
  stepping_ = false;
  done_ = true;
  try {
    rec_->Close();
  } catch (...) {
  }
  const RunFailure failure{e, sig, t_, engine_.Name(), engine_.Report().transport, rec_->rows()};
  std::string where = "no folder: the run was kept in memory";
  for (const auto& sink : sinks_) {
    if (std::string kept = sink->OnFail(failure); !kept.empty()) where = std::move(kept);
  }
  if (sig != 0) throw Interrupted(sig, "at t = " + Num(t_) + " s; " + where);
  if (bad_input) throw InvalidInput(std::string(e.what()) + " (" + where + ")");
  throw SimulationError(std::string(e.what()) + " (at t = " + Num(t_) + " s; " + where + ")");
}

}  // namespace accattack
