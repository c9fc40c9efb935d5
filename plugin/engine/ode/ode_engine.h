#pragma once

#include <memory>
#include <optional>
#include <string>

#include "engine/ode/ode_scenario.h"
#include "engine/engine.h"
#include "engine/engine_args.h"  // Integrator
#include "engine/ode/integrators.h"
#include "engine/ode/string_dynamics.h"
#include "io/experiment.h"
#include "model/validate.h"
#include "metrics/trajectory.h"

namespace accattack {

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

// The sampling steps a run of `end_s` seconds takes [s]: [max(1e-6, end / 1e9), end], at most
// kMaxRunSteps samples.
ValueRange OdeSamplingStepRange(double end_s);

// What an ODE run did, beyond its samples.
struct OdeRunStats {
  long samples = 0;          // sampling instants, including t = 0
  long rhs_evaluations = 0;  // right-hand side evaluations (rk4, dopri5)
  long steps = 0;            // accepted integration steps (sub-steps at window edges included)
  long rejected_steps = 0;   // dopri5
  double end_s = 0.0;        // last sampling instant [s]
};

// The reference ODE engine as a passive engine under the run session (engine/engine.h): the
// single-lane string of the experiment's SUMO files, all departing at t = 0. Advance() moves
// to the next sampling instant k dt: euler takes SUMO's update with the speeds the session
// commanded; rk4 and dopri5 integrate the right-hand side with the driven vehicles' law from
// the StageLaw (dopri5 chooses its own steps, never longer than dt, and interpolates).
// Attack schedules: fixed and periodic ones switch exactly at their edges (rk4 and dopri5 stop
// there); random and triggered ones are decided per step, as in the SUMO engine, so only
// euler takes them. Collisions (spacing <= 0 between successive vehicles, the follower as
// collider) are events of the sample where they are seen; the run goes on, as SUMO's
// collision.action=warn does.
class OdeEngine final : public Engine {
 public:
  // Validates the options and reads the string; throws InvalidInput for anything the ODE
  // engine does not model (LoadOdeScenario), euler with SUMO's multi-iteration IDM, or sensor
  // noise with rk4/dopri5 (random or triggered schedules: PlanAttacks). `exp` must outlive the
  // engine.
  OdeEngine(const Experiment& exp, OdeOptions opt);
  ~OdeEngine() override;

  const char* Name() const override { return "ode"; }
  double StepLength() const override { return dt_; }
  double VehicleEstimate() const override { return static_cast<double>(sc_.vehicles.size()); }
  // A run of at least one step.
  void CheckRun(double end) const override;
  std::vector<StartDeparture> StartDepartures() const override;  // the string, front to back
  // rk4/dopri5: refuses random or triggered schedules, and more than 1e7 switches before the
  // end; keeps the switch instants.
  void PlanAttacks(const std::vector<const SensorAttack*>& attacks, double end) override;
  bool HasJunctions() const override { return false; }
  bool MayOverrideCommands() const override { return false; }
  bool ObeysCommands() const override { return opt_.integrator == Integrator::kEuler; }
  void Start(const std::filesystem::path& sumo_outputs, double end) override;
  double StartTime() override { return 0.0; }
  void Advance() override;
  const EngineEvents& Events() override { return events_; }
  void Admit(int slot, const std::string& id) override;
  std::optional<int> SlotOf(const std::string& id) const override;
  std::string TypeOf(int slot) override;
  void SetType(int slot, const std::string& type) override;
  VehicleLimits Limits(int slot) override;
  void Leave(int slot) override;
  void Release(int slot) override;
  void Read(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states) override;
  void Command(int slot, const SpeedCommand& command) override;
  void SetStageLaw(const StageLaw* law) override { law_ = law; }
  void Close() override {}
  EngineReport Report() override { return {}; }

  const OdeScenario& scenario() const { return sc_; }
  // The integrator's counters so far.
  OdeRunStats stats() const;

 private:
  Eigen::Index VehicleOf(int slot) const;
  void StepEuler();
  void StepRk4(double ta, double tb);
  void StepDopri5(double tb);
  void BeginSegment(const OdeState& y);
  void CheckState(double t, const OdeState& y) const;
  void FindCollisions(double t);

  const Experiment& exp_;
  OdeOptions opt_;
  double dt_;
  OdeScenario sc_;
  std::unique_ptr<StringDynamics> dyn_;
  const StageLaw* law_ = nullptr;
  std::vector<int> slot_;             // vehicle index -> slot (-1: not admitted)
  std::vector<Eigen::Index> vehicle_;  // slot -> vehicle index
  std::vector<std::string> type_;      // vehicle index -> vType (setType)
  std::vector<double> commanded_;      // vehicle index -> commanded speed [m/s]
  std::vector<double> breaks_;         // rk4/dopri5: attack switch instants (PlanAttacks)
  bool planned_ = false;
  long k_ = -1;                        // sample index
  long steps_ = 0;
  OdeState y_, y_prev_;
  EngineEvents events_;
  // rk4 / dopri5
  std::unique_ptr<Rk4> rk4_;
  std::unique_ptr<Dopri5> dopri_;
  StringDynamics::BoundSides sides_;
  std::vector<double> edges_;  // dopri5 segment edges
  size_t segment_ = 0;
  double segment_mid_ = 0.0;
  bool dense_ready_ = false;
  long rk4_steps_ = 0;
};

}  // namespace accattack
