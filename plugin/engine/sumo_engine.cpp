#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "attack/activation.h"
#include "engine/run.h"
#include "engine/sumo/sumo_adapter.h"
#include "io/recorder.h"
#include "io/run_dir.h"
#include "io/sumo_scenario.h"
#include "io/summary.h"
#include "util/error.h"
#include "util/seeded_hash.h"

namespace accattack {

namespace {
// Speed mode for a controlled vehicle: SUMO's own safe speed, acceleration and deceleration
// limits off (bits 1, 2, 4 cleared), right of way (8) and red lights (16) kept, and 32 as
// SUMO-NOTES recommends: the controller owns car following, junctions still bind.
constexpr int kControlledSpeedMode = 32 | 16 | 8;
// Leader look-up distance for recording the true spacing of every vehicle [m].
constexpr double kMinLeaderLookup = 250.0;

std::string Num(double x) { return FormatNumber(x); }

// What acc-attack does with one vehicle, decided at its departure.
struct Driver {
  const AccController* controller = nullptr;
  const SensorAttack* attack = nullptr;
  std::optional<AttackActivation> activation;
  const SpeedProfile* profile = nullptr;
  bool taken_over = false;
  bool supervised = false;         // speed-mode bit 1: SUMO caps at its safe speed
  double commanded = -1.0;         // speed imposed for the end of the last step [m/s]
};

// The first attack of the campaign that takes this ACC vehicle (at most one per vehicle).
const SensorAttack* AssignAttack(const AttackSet& set, const std::string& id,
                                 const std::string& vtype, std::map<const SensorAttack*, long>& taken) {
  for (const auto& a : set.attacks) {
    const AttackTargets& tg = a->targets();
    bool hit = false;
    if (!a->vehicles().empty()) {
      hit = std::find(a->vehicles().begin(), a->vehicles().end(), id) != a->vehicles().end();
    } else if (!tg.vtype.empty()) {
      hit = tg.vtype == vtype;
    } else if (tg.share >= 0.0) {
      hit = UniformFromId(static_cast<std::uint64_t>(tg.seed) ^ 0x5bd1e995ull, id) < tg.share;
    } else if (tg.count >= 0) {
      hit = taken[a.get()] < tg.count;
    }
    if (hit) {
      ++taken[a.get()];
      return a.get();
    }
  }
  return nullptr;
}

bool IsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

// Refuses a run whose trajectory log would not fit on the output's file system, estimating
// rows from the vehicles the scenario defines (flows: their vehicle count or rate) at about
// 120 bytes a row.
void CheckOutputFits(const Experiment& exp, const std::filesystem::path& out, long steps,
                     TrajectoryFilter filter, long period_steps) {
  if (filter == TrajectoryFilter::kNone) return;
  const SumoScenario sc = LoadSumoScenario(exp.sumo_config);
  const double vehicles = static_cast<double>(std::max<size_t>(1, sc.vehicles.size() + 50 * sc.flow_ids.size()));
  const double rows = vehicles * static_cast<double>(steps / period_steps + 1);
  const double bytes = rows * 120.0;
  std::error_code ec;
  auto parent = std::filesystem::absolute(out).parent_path();
  while (!parent.empty() && !std::filesystem::exists(parent)) parent = parent.parent_path();
  const auto space = std::filesystem::space(parent, ec);
  if (!ec && bytes > static_cast<double>(space.available)) {
    throw InvalidInput("trajectories.csv would need about " + Num(std::round(bytes / 1e9)) +
                       " GB (" + Num(vehicles) + " vehicles x " + Num(static_cast<double>(steps)) +
                       " steps) but " + parent.string() + " has " +
                       Num(std::round(static_cast<double>(space.available) / 1e9)) +
                       " GB free: shorten --end, or use --trajectories none|acc|attacked or "
                       "--trajectory-period");
  }
}

}  // namespace

nlohmann::ordered_json RunOnSumo(const Experiment& exp, SumoAdapter& sumo, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = exp.step_length;
  const double end = opt.end_override.value_or(exp.end);
  if (!(end > 0.0) || !std::isfinite(end)) throw InvalidInput("--end " + Num(end) + ": expected > 0");
  const long steps = std::lround(end / dt);
  if (exp.metrics && exp.metrics->asv_end > end + 1e-9) {
    throw InvalidInput(exp.metrics->where + ": asvEnd=" + Num(exp.metrics->asv_end) +
                       " is after the end of the run (" + Num(end) + " s)");
  }
  const TrajectoryFilter filter = opt.trajectories.value_or(exp.output.trajectories);
  const double period = opt.trajectory_period.value_or(exp.output.period);
  const long period_steps = period > 0.0 ? std::max(1L, std::lround(period / dt)) : 1;

  double lookup = kMinLeaderLookup;
  for (const auto& [id, spec] : exp.controllers) {
    lookup = std::max(lookup, spec.controller->sensor_range_m());
  }

  // Up-front checks, so that no hour of work is lost to a value found late.
  constexpr long kMaxSteps = 1000000000;
  if (steps > kMaxSteps) {
    throw InvalidInput("end " + Num(end) + " s at step-length " + Num(dt) + " s is " +
                       Num(static_cast<double>(steps)) + " steps; more than 1e9 steps is refused");
  }
  CheckOutputFits(exp, opt.out_dir, steps, filter, period_steps);
  // Profiles are evaluated on (at most a million points of) the run's time grid; the loop
  // checks every step again.
  const long stride = std::max(1L, steps / 1000000);
  for (const auto& p : exp.profiles) {
    for (long k = 1; k <= steps + 1; k += stride) {
      const double tk = static_cast<double>(k) * dt;
      const double v = (*p.speed)(tk);
      if (!std::isfinite(v) || v < 0.0) {
        throw InvalidInput(p.where + ": speed profile gives " + Num(v) + " m/s at t = " + Num(tk) +
                           " s, expected a finite speed >= 0");
      }
    }
  }

  StagedDir dir(opt.out_dir);
  RunRecorder rec(dir.staging() / "trajectories.csv");
  if (exp.metrics) rec.KeepSeriesOnlyFor(exp.metrics->asv_vehicles);

  double t = 0.0;
  double t0 = 0.0;
  std::vector<std::string> loops;
  std::map<std::string, std::set<std::string>> loop_vehicles;
  try {
    if (opt.connect) {
      sumo.Connect(opt.connect->first, opt.connect->second);
    } else {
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
    }
    const SumoReadMode mode = opt.read_with_getters ? SumoReadMode::kGetters : SumoReadMode::kSubscriptions;
    loops = sumo.InductionLoops();

    std::map<std::string, Driver> drivers;
    std::map<std::string, double> decel;  // vType decel of each vehicle [m/s^2]
    std::map<const SensorAttack*, long> attack_taken;
    const bool progress = opt.progress && IsTerminal();
    auto last_progress = wall_start;
    t0 = sumo.Time();
    for (long k = 0; k <= steps; ++k) {
      sumo.Step();  // step k: departures and movement up to time t0 + k*dt
      t = t0 + static_cast<double>(k) * dt;
      const SumoStepEvents ev = sumo.Events();
      for (auto c : ev.collisions) {
        c.time = t;
        rec.RecordCollision(c);
      }
      for (const std::string& id : ev.departed) {
        std::string type = sumo.TypeOf(id);
        Driver d;
        if (const AccAssignment* rule = exp.AccRuleFor(id, type)) {
          if (!rule->set_type.empty() && rule->set_type != type) {
            sumo.SetType(id, rule->set_type);
            type = rule->set_type;
          }
          const ControllerSpec& spec = exp.controllers.at(rule->controller);
          d.controller = spec.controller.get();
          d.supervised = spec.sumo_supervisor;
          d.attack = AssignAttack(exp.attacks, id, type, attack_taken);
          if (d.attack) d.activation.emplace(*d.attack, id, t);
        } else {
          d.profile = exp.ProfileFor(id);
        }
        if (mode == SumoReadMode::kSubscriptions) sumo.Watch(id, lookup);
        VehicleAggregate& agg = rec.Vehicle(id);
        agg.type = type;
        drivers.emplace(id, std::move(d));
        decel[id] = sumo.Decel(id);
      }
      for (const std::string& id : ev.teleported) {
        // A teleported vehicle leaves control: SUMO moves it, not the controller.
        auto it = drivers.find(id);
        if (it != drivers.end() && it->second.taken_over) sumo.Release(id);
        if (it != drivers.end()) drivers.erase(it);
        rec.Vehicle(id).teleported = true;
      }
      for (const std::string& id : ev.arrived) {
        rec.Vehicle(id).arrive = t;
        drivers.erase(id);
      }
      for (const auto& loop : loops) {
        for (auto& v : sumo.InductionLoopVehicles(loop)) loop_vehicles[loop].insert(std::move(v));
      }

      const bool sample = k % period_steps == 0;
      const bool apply = k < steps;  // the last sample is recorded, not acted on
      for (const auto& [id, st] : sumo.ReadAll(lookup, mode)) {
        TrajectoryRow row;
        row.t = t;
        row.vehicle = id;
        row.lane = st.lane;
        row.pos = st.pos;
        row.speed = st.speed;
        // A vehicle's first sample has no previous step: SUMO reports departSpeed / dt for a
        // vehicle inserted moving, which is not an acceleration (and overflows VT-Micro).
        row.accel = rec.Vehicle(id).samples == 0 ? 0.0 : st.accel;
        row.truth = {st.spacing, st.leader_speed - st.speed, st.speed, st.has_leader};
        auto dit = drivers.find(id);
        Driver* d = dit == drivers.end() ? nullptr : &dit->second;
        if (d && d->controller) {
          const bool on = d->attack && d->activation->Update(t, st.edge, row.truth);
          row.control = d->controller->Step(dt, row.truth, d->attack, on);
          row.controller = d->controller;
          row.attack = d->attack;
          row.supervisor_intervened = d->commanded >= 0.0 && st.speed < d->commanded - 1e-6;
          if (apply) {
            if (!d->taken_over) {
              sumo.TakeOver(id, kControlledSpeedMode | (d->supervised ? 1 : 0));
              d->taken_over = true;
            }
            sumo.SetSpeed(id, row.control->next_speed);
            d->commanded = row.control->next_speed;
          }
        } else if (d && d->profile && apply) {
          const double v = (*d->profile->speed)(t + dt);
          if (!std::isfinite(v) || v < 0.0) {
            throw InvalidInput(d->profile->where + ": speed profile gives " + Num(v) +
                               " m/s at t = " + Num(t + dt) + " s, expected a finite speed >= 0");
          }
          if (!d->taken_over) {
            sumo.TakeOver(id, kControlledSpeedMode);
            d->taken_over = true;
          }
          sumo.SetSpeed(id, v);
        }
        VehicleAggregate& agg = rec.Vehicle(id);
        if (row.accel < -decel[id] - 1e-9) ++agg.hard_braking_steps;
        agg.time_loss_s = st.time_loss;
        bool write = sample && filter != TrajectoryFilter::kNone;
        if (filter == TrajectoryFilter::kAcc) write = write && row.control.has_value();
        if (filter == TrajectoryFilter::kAttacked) write = write && row.attack != nullptr;
        rec.Record(row, write);
      }
      if (progress) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_progress > std::chrono::seconds(1) || k == steps) {
          last_progress = now;
          const double wall = std::chrono::duration<double>(now - wall_start).count();
          std::fprintf(stderr, "\r  t = %8.1f s  vehicles %6zu  real-time factor %7.1fx ", t,
                       drivers.size(), wall > 0 ? (t - t0) / wall : 0.0);
          if (k == steps) std::fprintf(stderr, "\n");
        }
      }
    }

    sumo.Close();
  } catch (const std::exception& e) {
    // A failure mid-run (SUMO error, lost TraCI connection, bad profile value): keep the rows
    // written so far and mark the folder incomplete, so no one mistakes it for a finished run.
    const bool bad_input = dynamic_cast<const InvalidInput*>(&e) != nullptr;
    try {
      rec.Close();
    } catch (...) {
    }
    nlohmann::ordered_json partial;
    partial["tool"] = "acc-attack";
    partial["complete"] = false;
    partial["reason"] = e.what();
    partial["failed_at_s"] = t;
    partial["engine"] = "sumo";
    partial["transport"] = sumo.Transport();
    partial["experiment"] = exp.file.string();
    partial["trajectory_rows"] = rec.rows();
    partial["command"] = opt.command_line;
    WriteFileAtomically(dir.staging() / "summary.json", partial.dump(2) + "\n");
    dir.Commit();
    if (bad_input) throw;
    throw SimulationError(std::string(e.what()) + " (at t = " + Num(t) + " s; partial run kept in " +
                          opt.out_dir.string() + ", summary.json says \"complete\": false)");
  }
  rec.Close();

  RunInfo info;
  info.engine = "sumo";
  info.transport = sumo.Transport();
  info.command_line = opt.command_line;
  info.simulated_begin = t0;
  info.simulated_end = t;
  for (const auto& loop : loops) info.detector_vehicles[loop] = static_cast<long>(loop_vehicles[loop].size());
  nlohmann::ordered_json summary = BuildSummary(exp, rec, info);
  WriteFileAtomically(dir.staging() / "summary.json", summary.dump(2) + "\n");
  WriteFileAtomically(dir.staging() / "vehicles.csv", FormatVehiclesCsv(rec));
  dir.Commit();
  return summary;
}

}  // namespace accattack
