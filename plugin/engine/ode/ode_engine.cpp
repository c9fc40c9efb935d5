#include "engine/ode/ode_engine.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/ode/integrators.h"
#include "engine/ode/string_dynamics.h"
#include "io/run_dir.h"
#include "io/summary.h"
#include "model/validate.h"
#include "util/error.h"

namespace accattack {

const char* ToString(Integrator integrator) {
  switch (integrator) {
    case Integrator::kEuler:
      return "euler";
    case Integrator::kRk4:
      return "rk4";
    case Integrator::kDopri5:
      return "dopri5";
  }
  return "?";
}

Integrator ParseIntegrator(const std::string& name) {
  if (name == "euler") return Integrator::kEuler;
  if (name == "rk4") return Integrator::kRk4;
  if (name == "dopri5") return Integrator::kDopri5;
  throw InvalidInput("--integrator " + name + ": expected euler, rk4 or dopri5");
}

void OdeOptions::Validate() const {
  if (dt) RequirePositive("ODE engine", "--dt", *dt);
  if (rtol) {
    if (integrator != Integrator::kDopri5) {
      throw InvalidInput("--rtol " + FormatNumber(*rtol) + ": only --integrator dopri5 has a "
                         "tolerance (" + std::string(ToString(integrator)) + " has a fixed step)");
    }
    RequireInRange("ODE engine", "--rtol", *rtol, 1e-13, 1e-2);
  }
}

namespace {

std::string Num(double x) { return FormatNumber(x); }

// Recording and per-sample checks shared by the three integrators.
class Sampler {
 public:
  Sampler(const StringDynamics& dyn, double dt, const OdeSinks& sinks)
      : dyn_(dyn), sc_(dyn.scenario()), dt_(dt), sinks_(sinks), order_(sc_.vehicles.size()) {
    std::iota(order_.begin(), order_.end(), Eigen::Index{0});
    std::sort(order_.begin(), order_.end(), [&](Eigen::Index a, Eigen::Index b) {
      return sc_.vehicles[a].id < sc_.vehicles[b].id;  // SUMO's getIDList order
    });
  }

  // Sample k at time t of state y (y_prev: the previous sample's state, unused at k = 0).
  void Record(long k, double t, const OdeState& y, const OdeState& y_prev) {
    const Eigen::Index n = dyn_.vehicles();
    if (!y.allFinite()) {
      throw SimulationError("ODE state is not finite at t = " + Num(t) + " s");
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      if (y[i] > sc_.lane_length_m) {
        throw InvalidInput(sc_.vehicles[i].where + ": vehicle '" + sc_.vehicles[i].id +
                           "' reaches the end of edge '" + sc_.edge_id + "' (" +
                           Num(sc_.lane_length_m) + " m) at t = " + Num(t) +
                           " s; SUMO would remove it, which the ODE engine does not model "
                           "(lengthen the edge or shorten the run with --end)");
      }
    }
    for (const Eigen::Index i : order_) {
      const OdeVehicle& veh = sc_.vehicles[i];
      TrajectoryRow row;
      row.t = t;
      row.vehicle = veh.id;
      row.lane = sc_.lane_id;
      row.pos = y[i];
      row.speed = y[n + i];
      row.accel = k == 0 ? 0.0 : (y[n + i] - y_prev[n + i]) / dt_;
      row.truth = dyn_.Observe(i, y);
      if (veh.kind == DriverKind::kAcc) {
        row.control = veh.controller->Step(t, dt_, row.truth, veh.attack);
      }
      if (sinks_.row) sinks_.row(row);
    }
    for (Eigen::Index i = 1; i < n; ++i) {
      if (dyn_.Observe(i, y).s <= 0.0 && sinks_.collision) {
        sinks_.collision({t, sc_.vehicles[i].id, sc_.vehicles[i - 1].id});
      }
    }
    ++samples_;
  }

  long samples() const { return samples_; }

 private:
  const StringDynamics& dyn_;
  const OdeScenario& sc_;
  double dt_;
  const OdeSinks& sinks_;
  std::vector<Eigen::Index> order_;
  long samples_ = 0;
};

// Attack window edges strictly inside (0, end): the RHS is discontinuous there.
std::vector<double> Breakpoints(const OdeScenario& sc, double end) {
  std::vector<double> out;
  for (const OdeVehicle& veh : sc.vehicles) {
    if (veh.attack == nullptr) continue;
    for (const double b : {veh.attack->window().begin, veh.attack->window().end}) {
      if (b > 0.0 && b < end) out.push_back(b);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(),
                        [](double a, double b) { return b - a <= 1e-12 * std::max(1.0, b); }),
            out.end());
  return out;
}

void CheckEulerMatchesSumo(const OdeScenario& sc, double dt) {
  for (const OdeVehicle& veh : sc.vehicles) {
    if (veh.kind != DriverKind::kHuman) continue;
    // MSCFModel_IDM: max(1, int(TS / stepping + 0.5)) internal iterations per step.
    const int iterations = std::max(1, static_cast<int>(dt / veh.idm_stepping_s + 0.5));
    if (iterations != 1) {
      throw InvalidInput(veh.where + ": vehicle '" + veh.id + "': at a step of " + Num(dt) +
                         " s SUMO's IDM takes " + std::to_string(iterations) +
                         " sub-steps (stepping = " + Num(veh.idm_stepping_s) +
                         " s), which --integrator euler does not reproduce; use rk4/dopri5, a "
                         "smaller --dt, or vType stepping >= " + Num(dt / 1.5));
    }
  }
}

}  // namespace

OdeRunStats SimulateOde(const Experiment& exp, const OdeScenario& scenario, const OdeOptions& opt,
                        double end, const OdeSinks& sinks) {
  opt.Validate();
  const double dt = opt.dt.value_or(exp.step_length);
  if (!(end > 0.0) || !std::isfinite(end)) throw InvalidInput("--end " + Num(end) + ": expected > 0");
  const long steps = std::lround(end / dt);
  if (steps < 1) {
    throw InvalidInput("--dt " + Num(dt) + " s is longer than the run (" + Num(end) + " s)");
  }
  if (opt.integrator == Integrator::kEuler) CheckEulerMatchesSumo(scenario, dt);

  const StringDynamics dyn(scenario);
  Sampler sampler(dyn, dt, sinks);
  OdeRunStats stats;
  OdeState y = dyn.InitialState();
  OdeState y_prev = y;
  const auto sample_time = [dt](long k) { return static_cast<double>(k) * dt; };
  sampler.Record(0, 0.0, y, y_prev);
  const double t_end = sample_time(steps);
  const std::vector<double> breaks = Breakpoints(scenario, t_end);

  switch (opt.integrator) {
    case Integrator::kEuler: {
      OdeState y_next(y.size());
      for (long k = 1; k <= steps; ++k) {
        dyn.SumoStep(sample_time(k - 1), dt, y, y_next);
        y_prev.swap(y);
        y = y_next;
        sampler.Record(k, sample_time(k), y, y_prev);
        ++stats.steps;
      }
      break;
    }
    case Integrator::kRk4: {
      Rk4 rk4(y.size());
      for (long k = 1; k <= steps; ++k) {
        y_prev = y;
        const double ta = sample_time(k - 1);
        const double tb = sample_time(k);
        double u = ta;
        auto next_break = std::upper_bound(breaks.begin(), breaks.end(), ta + 1e-12 * dt);
        while (u < tb) {
          double w = tb;
          if (next_break != breaks.end() && *next_break < tb - 1e-12 * dt) w = *next_break++;
          const double clock = 0.5 * (u + w);
          rk4.Step([&](double t, const OdeState& yy, OdeState& dy) {
                     dyn.Derivative(t, clock, yy, dy);
                   },
                   u, w - u, y);
          dyn.Project(w, y);
          ++stats.steps;
          u = w;
        }
        sampler.Record(k, tb, y, y_prev);
      }
      stats.rhs_evaluations = rk4.evaluations();
      break;
    }
    case Integrator::kDopri5: {
      Dopri5Options dp;
      dp.rtol = opt.rtol.value_or(kDefaultRtol);
      dp.atol = dp.rtol;
      // Never step over a sampling interval: no feature of a speed profile v(t) can hide
      // between two stages, and every sample is interpolated within one step.
      dp.max_step = dt;
      Dopri5 dopri(dp);
      long next_k = 1;
      const double eps = 1e-9 * dt;
      OdeState y_sample(y.size());
      OdeState y_last_sample = y;
      std::vector<double> edges{0.0};
      edges.insert(edges.end(), breaks.begin(), breaks.end());
      edges.push_back(t_end);
      for (size_t s = 0; s + 1 < edges.size(); ++s) {
        const double a = edges[s];
        const double b = edges[s + 1];
        const double clock = 0.5 * (a + b);
        dopri.Integrate(
            [&](double t, const OdeState& yy, OdeState& dy) { dyn.Derivative(t, clock, yy, dy); },
            a, b, y,
            [&](const Dopri5DenseStep& step) {
              while (next_k <= steps && sample_time(next_k) <= step.t1() + eps) {
                const double tk = sample_time(next_k);
                y_sample = tk >= step.t1() - eps ? step.y1() : step.Eval(tk);
                dyn.Project(tk, y_sample);
                sampler.Record(next_k, tk, y_sample, y_last_sample);
                y_last_sample = y_sample;
                ++next_k;
              }
            },
            [&](double t, OdeState& yy) { return dyn.Project(t, yy); });
      }
      if (next_k != steps + 1) {
        throw SimulationError("dopri5 produced " + std::to_string(next_k - 1) + " of " +
                              std::to_string(steps) + " samples");
      }
      stats.rhs_evaluations = dopri.stats().evaluations;
      stats.steps = dopri.stats().accepted;
      stats.rejected_steps = dopri.stats().rejected;
      break;
    }
  }
  stats.samples = sampler.samples();
  stats.end_s = t_end;
  return stats;
}

nlohmann::ordered_json RunOnOde(const Experiment& exp, const OdeOptions& ode, const RunOptions& opt) {
  ode.Validate();
  const double end = opt.end_override.value_or(exp.end);
  const OdeScenario scenario = LoadOdeScenario(exp);

  StagedDir dir(opt.out_dir);
  RunRecorder rec(dir.staging() / "trajectories.csv");
  OdeSinks sinks;
  sinks.row = [&rec](const TrajectoryRow& row) { rec.Record(row); };
  sinks.collision = [&rec](const CollisionEvent& c) { rec.RecordCollision(c); };
  const OdeRunStats stats = SimulateOde(exp, scenario, ode, end, sinks);
  rec.Close();

  RunInfo info{"ode", opt.command_line, stats.end_s};
  nlohmann::ordered_json summary = BuildSummary(exp, rec, info);
  summary["step_length_s"] = ode.dt.value_or(exp.step_length);  // the sampling step
  WriteFileAtomically(dir.staging() / "summary.json", summary.dump(2) + "\n");
  dir.Commit();
  return summary;
}

}  // namespace accattack
