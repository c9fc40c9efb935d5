#include "engine/ode/ode_engine.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "attack/activation.h"
#include "engine/ode/integrators.h"
#include "engine/ode/string_dynamics.h"
#include "io/run_dir.h"
#include "io/summary.h"
#include "session/run_session.h"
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
      throw InvalidInput("--rtol " + FormatNumber(*rtol) +
                         ": only --integrator dopri5 has a "
                         "tolerance (" +
                         std::string(ToString(integrator)) + " has a fixed step)");
    }
    RequireInRange("ODE engine", "--rtol", *rtol, 1e-13, 1e-2);
  }
}

namespace {

std::string Num(double x) { return FormatNumber(x); }

using AttackFlags = StringDynamics::AttackFlags;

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

  // Sample k at time t of state y (y_prev: the previous sample's state, unused at k = 0), with
  // the attacks on as `attack_on` says at t.
  void Record(long k, double t, const OdeState& y, const OdeState& y_prev,
              const AttackFlags& attack_on) {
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
        row.control =
            veh.controller->Step(dt_, row.truth, veh.attack, attack_on[i] != 0, dyn_.NoiseAt(i, k));
        row.controller = veh.controller.get();
        row.attack = veh.attack;
      }
      if (sinks_.row) sinks_.row(row, k);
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

// Which attacks are on at time t, for schedules that depend on time alone.
AttackFlags TimeOnlyFlags(const OdeScenario& sc, double t) {
  AttackFlags on(sc.vehicles.size(), 0);
  for (size_t i = 0; i < sc.vehicles.size(); ++i) {
    if (sc.vehicles[i].attack != nullptr) on[i] = sc.vehicles[i].attack->ActiveAt(t) ? 1 : 0;
  }
  return on;
}

// Instants strictly inside (0, end) where a time-only attack schedule switches: the RHS is
// discontinuous there, so rk4 and dopri5 end a step exactly on each.
std::vector<double> Breakpoints(const OdeScenario& sc, double end) {
  constexpr size_t kMaxBreakpoints = 10'000'000;
  std::vector<double> out;
  const auto add = [&](double b) {
    if (b > 0.0 && b < end) out.push_back(b);
    if (out.size() > kMaxBreakpoints) {
      throw InvalidInput("attack schedules switch more than " + std::to_string(kMaxBreakpoints) +
                         " times before t = " + Num(end) + " s");
    }
  };
  for (const OdeVehicle& veh : sc.vehicles) {
    if (veh.attack == nullptr) continue;
    const TimeWindow& w = veh.attack->window();
    const AttackSchedule& s = veh.attack->schedule();
    add(w.begin);
    add(w.end);
    if (s.kind() == AttackSchedule::Kind::kPeriodic) {
      const double stop = std::min(w.end, end);
      for (long m = 0;; ++m) {
        const double on = w.begin + static_cast<double>(m) * s.period;
        if (on >= stop) break;
        add(on);
        add(on + s.duty * s.period);
      }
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
                         "smaller --dt, or vType stepping >= " +
                         Num(dt / 1.5));
    }
  }
}

void CheckTimeOnlySchedules(const OdeScenario& sc, Integrator integrator) {
  for (const OdeVehicle& veh : sc.vehicles) {
    if (veh.attack != nullptr && !veh.attack->DependsOnTimeOnly()) {
      throw InvalidInput("attack '" + veh.attack->id() + "' on vehicle '" + veh.id +
                         "' has a random or triggered schedule, which is switched per step "
                         "(as in SUMO): --integrator " +
                         std::string(ToString(integrator)) +
                         " does not take it, use --integrator euler");
    }
  }
}

}  // namespace

// Sensor noise is drawn once per step: only the sampled euler update takes it.
static void CheckNoiseIntegrator(const Experiment& exp, Integrator integrator) {
  if (exp.noise.enabled() && integrator != Integrator::kEuler) {
    throw InvalidInput(exp.noise.where + ": sensor noise is drawn once per step, which only "
                       "--integrator euler samples (rk4 and dopri5 integrate a smooth "
                       "right-hand side); use --integrator euler");
  }
}

// Everything SimulateOde refuses before its first step; returns the number of steps.
static long CheckOdeRun(const Experiment& exp, const OdeScenario& scenario, const OdeOptions& opt,
                        double end) {
  opt.Validate();
  const double dt = opt.dt.value_or(exp.step_length);
  if (!(end > 0.0) || !std::isfinite(end))
    throw InvalidInput("--end " + Num(end) + ": expected > 0");
  const long steps = std::lround(end / dt);
  if (steps < 1) {
    throw InvalidInput("--dt " + Num(dt) + " s is longer than the run (" + Num(end) + " s)");
  }
  if (opt.integrator == Integrator::kEuler) {
    CheckEulerMatchesSumo(scenario, dt);
  } else {
    CheckTimeOnlySchedules(scenario, opt.integrator);
  }
  CheckNoiseIntegrator(exp, opt.integrator);
  return steps;
}

OdeRunStats SimulateOde(const Experiment& exp, const OdeScenario& scenario, const OdeOptions& opt,
                        double end, const OdeSinks& sinks) {
  const long steps = CheckOdeRun(exp, scenario, opt, end);
  const double dt = opt.dt.value_or(exp.step_length);
  StringDynamics dyn(scenario);
  dyn.SetNoise(exp.noise);
  const Eigen::Index n = dyn.vehicles();
  Sampler sampler(dyn, dt, sinks);
  OdeRunStats stats;
  OdeState y = dyn.InitialState();
  OdeState y_prev = y;
  const auto sample_time = [dt](long k) { return static_cast<double>(k) * dt; };
  const double t_end = sample_time(steps);

  switch (opt.integrator) {
    case Integrator::kEuler: {
      // Attack activity decided once per step from the state at t, exactly as RunOnSumo does.
      std::vector<std::optional<AttackActivation>> activation(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (scenario.vehicles[i].attack)
          activation[i].emplace(*scenario.vehicles[i].attack, scenario.vehicles[i].id, 0.0);
      }
      AttackFlags on(n, 0);
      OdeState y_next(y.size());
      for (long k = 0; k <= steps; ++k) {
        const double t = sample_time(k);
        for (Eigen::Index i = 0; i < n; ++i) {
          if (activation[i]) on[i] = activation[i]->Update(t, scenario.edge_id, dyn.Observe(i, y));
        }
        sampler.Record(k, t, y, y_prev, on);
        if (k == steps) break;
        dyn.SumoStep(t, dt, y, on, y_next);
        y_prev.swap(y);
        y = y_next;
        ++stats.steps;
      }
      break;
    }
    case Integrator::kRk4: {
      const std::vector<double> breaks = Breakpoints(scenario, t_end);
      Rk4 rk4(y.size());
      StringDynamics::BoundSides sides;
      dyn.Project(0.0, y, &sides);
      sampler.Record(0, 0.0, y, y_prev, TimeOnlyFlags(scenario, 0.0));
      for (long k = 1; k <= steps; ++k) {
        y_prev = y;
        const double ta = sample_time(k - 1);
        const double tb = sample_time(k);
        double u = ta;
        auto next_break = std::upper_bound(breaks.begin(), breaks.end(), ta + 1e-12 * dt);
        while (u < tb) {
          double w = tb;
          if (next_break != breaks.end() && *next_break < tb - 1e-12 * dt) w = *next_break++;
          const AttackFlags on = TimeOnlyFlags(scenario, 0.5 * (u + w));
          rk4.Step([&](double t, const OdeState& yy,
                       OdeState& dy) { dyn.Derivative(t, yy, on, sides, dy); },
                   u, w - u, y);
          dyn.Project(w, y, &sides);
          ++stats.steps;
          u = w;
        }
        sampler.Record(k, tb, y, y_prev, TimeOnlyFlags(scenario, tb));
      }
      stats.rhs_evaluations = rk4.evaluations();
      break;
    }
    case Integrator::kDopri5: {
      const std::vector<double> breaks = Breakpoints(scenario, t_end);
      Dopri5Options dp;
      dp.rtol = opt.rtol.value_or(kDefaultRtol);
      dp.atol = dp.rtol;
      // Never step over a sampling interval: no feature of a speed profile v(t) can hide
      // between two stages. It also keeps the laws' kinks (acceleration saturation, IDM's
      // max(0, .), speed bounds), which the embedded error estimate does not see, inside short
      // steps: with a 1 s cap and rtol 1e-8, Case 3 was 1.5e-4 m/s off a tight reference.
      dp.max_step = dt;
      Dopri5 dopri(dp);
      StringDynamics::BoundSides sides;
      dyn.Project(0.0, y, &sides);
      sampler.Record(0, 0.0, y, y_prev, TimeOnlyFlags(scenario, 0.0));
      long next_k = 1;
      const double eps = 1e-9 * dt;
      OdeState y_sample(y.size());
      OdeState y_last_sample = y;
      std::vector<double> edges{0.0};
      edges.insert(edges.end(), breaks.begin(), breaks.end());
      edges.push_back(t_end);
      for (size_t s = 0; s + 1 < edges.size(); ++s) {
        const AttackFlags on = TimeOnlyFlags(scenario, 0.5 * (edges[s] + edges[s + 1]));
        dopri.Integrate([&](double t, const OdeState& yy,
                            OdeState& dy) { dyn.Derivative(t, yy, on, sides, dy); },
                        edges[s], edges[s + 1], y,
                        [&](const Dopri5DenseStep& step) {
                          while (next_k <= steps && sample_time(next_k) <= step.t1() + eps) {
                            const double tk = sample_time(next_k);
                            y_sample = tk >= step.t1() - eps ? step.y1() : step.Eval(tk);
                            dyn.Project(tk, y_sample);
                            sampler.Record(next_k, tk, y_sample, y_last_sample,
                                           TimeOnlyFlags(scenario, tk));
                            y_last_sample = y_sample;
                            ++next_k;
                          }
                        },
                        [&](double t, OdeState& yy) { return dyn.Project(t, yy, &sides); });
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

nlohmann::ordered_json RunOnOde(const Experiment& exp, const OdeOptions& ode, const RunOptions& opt,
                                OdeRunStats* stats_out) {
  ode.Validate();
  const double dt = ode.dt.value_or(exp.step_length);
  RunSession session(exp, opt, dt, "ode");
  const OdeScenario scenario = LoadOdeScenario(exp);
  CheckOdeRun(exp, scenario, ode, session.end());  // before the folder exists

  session.Open();
  RunRecorder& rec = session.recorder();
  std::map<std::string, double> decel;
  for (const OdeVehicle& veh : scenario.vehicles) {
    rec.Vehicle(veh.id).type = veh.type;
    decel[veh.id] = veh.decel_mps2;
  }
  OdeSinks sinks;
  double t_last = 0.0;
  sinks.row = [&](const TrajectoryRow& row, long k) {
    session.ThrowIfInterrupted();
    t_last = row.t;
    session.Record(row, k, decel[row.vehicle]);
  };
  sinks.collision = [&rec](const CollisionEvent& c) { rec.RecordCollision(c); };
  OdeRunStats stats;
  try {
    stats = SimulateOde(exp, scenario, ode, session.end(), sinks);
  } catch (const std::exception& e) {
    RunInfo failed;
    session.Fail(e, t_last, failed);
  }
  if (stats_out != nullptr) *stats_out = stats;

  RunInfo info;
  info.engine = "ode";
  info.command_line = opt.command_line;
  info.simulated_begin = 0.0;
  info.simulated_end = stats.end_s;
  return session.Finish(info);
}

}  // namespace accattack
