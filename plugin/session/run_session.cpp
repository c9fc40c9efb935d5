#include "session/run_session.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"
#include "util/interrupt.h"
#include "util/json_text.h"

namespace accattack {

namespace {
std::string Num(double x) { return FormatNumber(x); }
}  // namespace

RunSession::RunSession(const Experiment& exp, const RunOptions& opt, double step_s,
                       std::string engine)
    : exp_(exp), opt_(opt), engine_(std::move(engine)), step_(step_s) {
  end_ = opt.end_override.value_or(exp.end);
  if (!kEndRange.Contains(end_)) {
    throw InvalidInput("--end " + Num(end_) + ": expected " + kEndRange.Text());
  }
  if (exp.metrics && exp.metrics->asv_end > end_ + 1e-9) {
    throw InvalidInput(exp.metrics->where + ": asvEnd=" + Num(exp.metrics->asv_end) +
                       " is after the end of the run (" + Num(end_) + " s)");
  }
  steps_ = std::lround(end_ / step_);
  // Up-front checks, so that no hour of work is lost to a value found late.
  if (steps_ > kMaxRunSteps) {
    throw InvalidInput("end " + Num(end_) + " s at step-length " + Num(step_) + " s is " +
                       Num(static_cast<double>(steps_)) + " steps; more than 1e9 steps is refused");
  }
  filter_ = opt.trajectories.value_or(exp.output.trajectories);
  const double period = opt.trajectory_period.value_or(exp.output.period);
  if (opt.trajectory_period && !TrajectoryPeriodRange(end_).Contains(period)) {
    throw InvalidInput("--trajectory-period " + Num(period) + ": expected " +
                       TrajectoryPeriodRange(end_).Text() + " (0: every step)");
  }
  period_steps_ = period > 0.0 ? std::max(1L, std::lround(period / step_)) : 1;
}

void RunSession::CheckProfiles() const {
  // The loop checks every step again.
  const long stride = std::max(1L, steps_ / 1000000);
  for (const auto& p : exp_.profiles) {
    for (long k = 1; k <= steps_ + 1; k += stride) {
      const double tk = static_cast<double>(k) * step_;
      const double v = (*p.speed)(tk);
      if (!std::isfinite(v) || v < 0.0) {
        throw InvalidInput(p.where + ": speed profile gives " + Num(v) + " m/s at t = " + Num(tk) +
                           " s, expected a finite speed >= 0");
      }
    }
  }
}

void RunSession::CheckOutputFits(double vehicles) const {
  if (filter_ == TrajectoryFilter::kNone) return;
  const double rows = vehicles * static_cast<double>(steps_ / period_steps_ + 1);
  const double bytes = rows * 120.0;
  std::error_code ec;
  auto parent = std::filesystem::absolute(opt_.out_dir).parent_path();
  while (!parent.empty() && !std::filesystem::exists(parent)) parent = parent.parent_path();
  const auto space = std::filesystem::space(parent, ec);
  if (!ec && bytes > static_cast<double>(space.available)) {
    throw InvalidInput("trajectories.csv would need about " + Num(std::round(bytes / 1e9)) +
                       " GB (" + Num(vehicles) + " vehicles x " + Num(static_cast<double>(steps_)) +
                       " steps) but " + parent.string() + " has " +
                       Num(std::round(static_cast<double>(space.available) / 1e9)) +
                       " GB free: shorten --end, or use --trajectories none|acc|attacked or "
                       "--trajectory-period");
  }
}

void RunSession::Open() {
  dir_ = std::make_unique<StagedDir>(opt_.out_dir);
  std::vector<std::string> alarm_columns;
  for (const auto& d : exp_.detectors) alarm_columns.push_back(d.id);
  rec_ = std::make_unique<RunRecorder>(dir_->staging() / "trajectories.csv", exp_.fuel, alarm_columns);
  if (!exp_.detectors.empty()) {
    detection_ = std::make_unique<DetectionMonitor>(exp_.detectors, exp_.noise.seed);
  }
  // Full speed series only for the ASV vehicles (memory stays flat in run length otherwise).
  rec_->KeepSeriesOnlyFor(exp_.metrics ? exp_.metrics->asv_vehicles : std::vector<std::string>{});
}

void RunSession::ThrowIfInterrupted() const {
  if (const int sig = PendingSignal()) throw Interrupted(sig);
}

void RunSession::Record(const TrajectoryRow& row, long k, double decel_mps2) {
  VehicleAggregate& agg = rec_->Vehicle(row.vehicle);
  if (row.accel < -decel_mps2 - 1e-9) ++agg.hard_braking_steps;
  bool write = k % period_steps_ == 0 && filter_ != TrajectoryFilter::kNone;
  if (filter_ == TrajectoryFilter::kAcc) write = write && row.control.has_value();
  if (filter_ == TrajectoryFilter::kAttacked) write = write && row.attack != nullptr;
  const std::vector<std::uint8_t>* alarms = nullptr;
  if (detection_ && row.control) {
    const ControlStep& c = *row.control;
    DetectorInput in;
    in.k = k;
    in.t = row.t;
    in.dt = step_;
    in.has_leader = c.perceived.has_leader;
    in.new_track = row.leader_changed;
    in.s = c.perceived.s;
    in.dv = c.perceived.dv;
    in.v = row.speed;
    in.accel = c.accel_applied;
    in.leader_speed_known = row.truth.has_leader;
    in.leader_speed_true = row.truth.v + row.truth.dv;
    in.truth = c.truth;
    in.attack = row.attack ? row.attack : exp_.attacks.ForVehicle(row.vehicle);
    in.attack_active = c.attack_active;
    const AccController* ctl = row.controller ? row.controller : exp_.ControllerFor(row.vehicle);
    in.law = ctl ? &ctl->law() : nullptr;
    alarms = &detection_->Update(row.vehicle, in);
  }
  rec_->Record(row, write, alarms);
}

nlohmann::ordered_json RunSession::Finish(const RunInfo& info) {
  rec_->Close();
  nlohmann::ordered_json summary = BuildSummary(exp_, *rec_, info);
  if (exp_.noise.enabled()) {
    summary["noise"] = {{"spacing_m", exp_.noise.sigma_s_m},
                        {"relative_speed_mps", exp_.noise.sigma_dv_mps},
                        {"seed", exp_.noise.seed}};
  }
  if (detection_) summary["detection"] = detection_->ToJson();
  if (engine_ == "ode") summary["step_length_s"] = step_;  // the sampling step
  WriteFileAtomically(dir_->staging() / "summary.json", DumpJson(summary, 2) + "\n");
  WriteFileAtomically(dir_->staging() / "vehicles.csv", FormatVehiclesCsv(*rec_));
  dir_->Commit(/*complete=*/true);
  return summary;
}

void RunSession::Fail(const std::exception& e, double t, const RunInfo& info) {
  // A failure mid-run (SUMO error, lost TraCI connection, bad profile value): keep the rows
  // written so far and mark the folder incomplete, so no one mistakes it for a finished run.
  const bool bad_input = dynamic_cast<const InvalidInput*>(&e) != nullptr;
  const int sig = PendingSignal();
  try {
    rec_->Close();
  } catch (...) {
  }
  nlohmann::ordered_json partial;
  partial["tool"] = "acc-attack";
  partial["complete"] = false;
  partial["reason"] = sig != 0 ? "interrupted" : e.what();
  if (sig != 0) {
    partial["signal"] = SignalName(sig);
    if (dynamic_cast<const Interrupted*>(&e) == nullptr) partial["error"] = e.what();
  }
  partial["failed_at_s"] = t;
  partial["engine"] = engine_;
  if (!info.transport.empty()) partial["transport"] = info.transport;
  partial["experiment"] = exp_.file.string();
  partial["trajectory_rows"] = rec_->rows();
  partial["command"] = opt_.command_line;
  WriteFileAtomically(dir_->staging() / "summary.json", DumpJson(partial, 2) + "\n");
  const bool beside = std::filesystem::exists(opt_.out_dir) && IsCompleteRun(opt_.out_dir);
  const std::filesystem::path kept = dir_->Commit(/*complete=*/false);
  std::string where = "partial run kept in " + kept.string() + ", summary.json says \"complete\": false";
  if (beside) where += "; the complete run in " + opt_.out_dir.string() + " is unchanged";
  if (sig != 0) throw Interrupted(sig, "at t = " + Num(t) + " s; " + where);
  if (bad_input) throw InvalidInput(std::string(e.what()) + " (" + where + ")");
  throw SimulationError(std::string(e.what()) + " (at t = " + Num(t) + " s; " + where + ")");
}

}  // namespace accattack
