#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "engine/ode/ode_scenario.h"
#include "session/run_options.h"
#include "io/experiment.h"
#include "session/recorder.h"
#include "metrics/trajectory.h"

namespace accattack {

enum class Integrator {
  kEuler,   // SUMO's own update: reproduces the SUMO engine step for step
  kRk4,     // classical Runge-Kutta, fixed step
  kDopri5,  // Dormand-Prince 5(4), adaptive, dense output at the sampling step (Matlab ode45)
};

const char* ToString(Integrator integrator);
// "euler", "rk4" or "dopri5"; throws InvalidInput otherwise.
Integrator ParseIntegrator(const std::string& name);

// Default dopri5 tolerance: rtol, and atol in m and m/s. With steps capped at the sampling
// step it rejects no step on the paper cases and agrees with rk4 at dt = 0.01 s to 3.1e-6 m/s
// (Case 4; 2.6e-7 m/s in Case 3), README "ODE engine".
inline constexpr double kDefaultRtol = 1e-8;

// How the ODE engine integrates (acc-attack run --engine ode ...).
struct OdeOptions {
  Integrator integrator = Integrator::kEuler;
  // Sampling step [s]: records are at t = k dt; euler and rk4 integrate with it; dopri5 chooses
  // its own steps (never longer than dt) and interpolates. Unset: the experiment's
  // step-length. > 0, at most the run's end.
  std::optional<double> dt;
  // dopri5 relative tolerance (and absolute tolerance in m, m/s), in [1e-13, 1e-2]. Unset:
  // kDefaultRtol. Only meaningful for dopri5.
  std::optional<double> rtol;

  // Throws InvalidInput naming the option, value and violated constraint.
  void Validate() const;
};

// What an ODE run did, beyond its samples.
struct OdeRunStats {
  long samples = 0;          // sampling instants, including t = 0
  long rhs_evaluations = 0;  // right-hand side evaluations (rk4, dopri5)
  long steps = 0;            // accepted integration steps (sub-steps at window edges included)
  long rejected_steps = 0;   // dopri5
  double end_s = 0.0;        // last sampling instant [s]
};

// Receivers of a run's output: one row per vehicle per sample k (at t = k dt, in the SUMO
// engine's order: vehicle ids sorted as strings), and each sample's contacts (spacing <= 0)
// between successive vehicles, the follower as collider.
struct OdeSinks {
  std::function<void(const TrajectoryRow&, long k)> row;
  std::function<void(const CollisionEvent&)> collision;
};

// Integrates the string from t = 0 to `end` [s] and streams the samples. No files. Attack
// schedules: fixed and periodic ones switch exactly at their edges (rk4 and dopri5 stop
// there); random and triggered ones are decided per step (AttackActivation) as in the SUMO
// engine, so only euler takes them. Throws InvalidInput for unsupported combinations (also
// euler with SUMO's multi-iteration IDM) and when a vehicle reaches the end of the edge (SUMO
// would remove it); SimulationError if the integration fails (non-finite state, step-size
// underflow).
OdeRunStats SimulateOde(const Experiment& exp, const OdeScenario& scenario, const OdeOptions& opt,
                        double end, const OdeSinks& sinks);

// acc-attack run --engine ode: loads the string from the experiment's SUMO files, simulates it,
// writes trajectories.csv, summary.json and vehicles.csv (the SUMO engine's columns and keys,
// <output> filter and period included; engine "ode", step_length_s the sampling step, no
// "transport" and no time loss, which are SUMO's) atomically into opt.out_dir and returns
// summary.json. A collision is a result, not an error: the run goes on as SUMO's
// collision.action=warn does. `stats`, if given, receives the integrator's counters.
nlohmann::ordered_json RunOnOde(const Experiment& exp, const OdeOptions& ode, const RunOptions& opt,
                                OdeRunStats* stats = nullptr);

}  // namespace accattack
