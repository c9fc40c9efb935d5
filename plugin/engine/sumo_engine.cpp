#include <cmath>
#include <cstdlib>
#include <set>

#include "engine/run.h"
#include "engine/sumo/sumo_adapter.h"
#include "io/recorder.h"
#include "io/run_dir.h"
#include "io/summary.h"
#include "util/error.h"

namespace accattack {

namespace {
// Speed mode for a controlled vehicle: all of SUMO's own safety checks off (bits 1, 2, 4),
// keep right of way and red lights (8, 16); 32 as SUMO-NOTES recommends.
constexpr int kControlledSpeedMode = 32 | 16 | 8;
// Leader look-up distance for recording the true spacing of every vehicle [m].
constexpr double kMinLeaderLookup = 250.0;

std::string Num(double x) { return FormatNumber(x); }
}  // namespace

nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt) {
  const double dt = exp.step_length;
  const double end = opt.end_override.value_or(exp.end);
  if (!(end > 0.0) || !std::isfinite(end)) throw InvalidInput("--end " + Num(end) + ": expected > 0");
  const long steps = std::lround(end / dt);
  if (exp.metrics && exp.metrics->asv_end > end + 1e-9) {
    throw InvalidInput(exp.metrics->where + ": asvEnd=" + Num(exp.metrics->asv_end) +
                       " is after the end of the run (" + Num(end) + " s)");
  }

  double lookup = kMinLeaderLookup;
  for (const auto& [id, spec] : exp.controllers) {
    lookup = std::max(lookup, spec.controller->sensor_range_m());
  }

  StagedDir dir(opt.out_dir);
  RunRecorder rec(dir.staging() / "trajectories.csv");

  std::vector<std::string> args{"-c", exp.sumo_config.string(),
                                "--step-length", Num(dt),
                                "--begin", "0",
                                "--end", Num(end + 10 * dt),
                                "--seed", std::to_string(exp.seed),
                                "--collision.mingap-factor", "0",
                                "--collision.action", "warn",
                                "--no-step-log", "true",
                                "--duration-log.disable", "true",
                                "--xml-validation", "never"};
  if (!opt.simulator_warnings) args.insert(args.end(), {"--no-warnings", "true"});
  sumo.Start(args);

  std::set<std::string> taken_over;
  double t = 0.0;
  for (long k = 0; k <= steps; ++k) {
    sumo.Step();  // step k: departures and movement up to time k*dt
    t = static_cast<double>(k) * dt;
    for (auto& c : sumo.Collisions()) {
      c.time = t;
      rec.RecordCollision(c);
    }
    for (const std::string& id : sumo.VehicleIds()) {
      const SumoVehicleState st = sumo.Read(id, lookup);
      TrajectoryRow row;
      row.t = t;
      row.vehicle = id;
      row.lane = st.lane;
      row.pos = st.pos;
      row.speed = st.speed;
      row.accel = st.accel;
      row.truth = {st.spacing, st.leader_speed - st.speed, st.speed, st.has_leader};
      const bool apply = k < steps;  // the last sample is recorded, not acted on
      if (const AccController* ctl = exp.ControllerFor(id)) {
        row.control = ctl->Step(t, dt, row.truth, exp.attacks.ForVehicle(id));
        if (apply) {
          if (taken_over.insert(id).second) sumo.TakeOver(id, kControlledSpeedMode);
          sumo.SetSpeed(id, row.control->next_speed);
        }
      } else if (const SpeedProfile* prof = exp.ProfileFor(id); prof != nullptr && apply) {
        const double v = (*prof->speed)(t + dt);
        if (!std::isfinite(v) || v < 0.0) {
          throw InvalidInput(prof->where + ": speed profile gives " + Num(v) + " m/s at t = " +
                             Num(t + dt) + " s, expected a finite speed >= 0");
        }
        if (taken_over.insert(id).second) sumo.TakeOver(id, kControlledSpeedMode);
        sumo.SetSpeed(id, v);
      }
      rec.Record(row);
    }
  }
  sumo.Close();
  rec.Close();

  RunInfo info{"sumo", opt.command_line, t};
  nlohmann::ordered_json summary = BuildSummary(exp, rec, info);
  WriteFileAtomically(dir.staging() / "summary.json", summary.dump(2) + "\n");
  dir.Commit();
  return summary;
}

}  // namespace accattack
