#pragma once

#include <vector>

#include "engine/engine.h"
#include "engine/ode/integrators.h"
#include "engine/ode/ode_scenario.h"
#include "model/observation.h"

namespace accattack {

// The string of seed eq. 2.4-2.5 / 3.2 on Eigen vectors:
//   y = [x_0 .. x_{n-1}, v_0 .. v_{n-1}],  vehicle 0 at the front, vehicle i follows i - 1,
//   dx_i/dt = v_i,  dv_i/dt = actuator(law_i(s_i, dv_i, v_i))   (law_i falsified when attacked),
// with s_i = x_{i-1} - l_{i-1} - x_i and dv_i = v_{i-1} - v_i (seed eq. 2.3). The humans' IDM
// is the project's pure law with SUMO's bounds; the ACC vehicles' law is the run session's
// vehicle pipeline, reached through the commanded speeds (SumoStep) or the StageLaw
// (Derivative): nothing here re-implements it. A profile vehicle's speed is v(t) of its
// <profile>; its v entry only stores the last sampled value.
class StringDynamics {
 public:
  // Keeps a reference: `scenario` must outlive this object.
  explicit StringDynamics(const OdeScenario& scenario);

  Eigen::Index vehicles() const { return n_; }
  Eigen::Index dimension() const { return 2 * n_; }
  const OdeScenario& scenario() const { return sc_; }

  // Departure positions and speeds.
  OdeState InitialState() const;

  // True observation of vehicle i in state y (no leader for vehicle 0).
  Observation Observe(Eigen::Index i, const OdeState& y) const;

  // The driven vehicles' law between samples (rk4, dopri5), and vehicle i's slot in it.
  void SetStageLaw(const StageLaw* law, std::vector<int> slots);

  // SUMO's update over [t, t + dt] (SUMO-NOTES): every vehicle reacts to the state at t
  // (leaders' speeds of the previous step): an ACC or profile vehicle i gets the speed the
  // session commanded, commanded[i] (its pipeline's next speed, or v(t + dt)), a human IDM's
  // (commanded[i] NaN; a human the session commands, under a <probe>, takes commanded[i]) next speed (clip(v + sat(a) dt, 0, vmax) with SUMO's IDM braking bound and maxSpeed), then
  // x_{k+1} = x_k + v_{k+1} dt (semi-implicit Euler). One SUMO rule beyond the laws is mirrored
  // here and only here: a next speed below 1e-4 * dt m/s (SUMO's NUMERICAL_EPS_SPEED, 1e-5 m/s
  // at 0.1 s) becomes 0, for every vehicle.
  void SumoStep(double dt, const OdeState& y, const std::vector<double>& commanded,
                OdeState& y_next) const;

  // Which speed bound each vehicle sits on at the start of a step: -1 at 0, +1 at vmax, 0 none.
  using BoundSides = std::vector<signed char>;

  // Right-hand side of seed eq. 2.4-2.5 / 3.2 at time t, the ACC vehicles' attacks on or off
  // as their schedules say at `schedule_t` (an instant of the current segment: attack windows
  // switch only at segment edges, so the RHS is smooth inside one).
  // The speed bounds [0, vmax] are handled with the bound mode frozen over a step: a vehicle on
  // a bound at the step start (`sides`) gets dv/dt = 0 while its acceleration points out of
  // [0, vmax]; every other vehicle integrates its acceleration freely and Project() clamps it at
  // the step end, so a bound reached mid-step under constant acceleration is hit exactly. dx/dt
  // is clamp(v, 0, vmax): a standing vehicle never creeps backwards.
  void Derivative(double t, double schedule_t, const OdeState& y, const BoundSides& sides,
                  OdeState& dydt) const;

  // Puts profile speeds to v(t), clamps the other speeds to [0, vmax] and updates `sides` (if
  // given) to the bounds the speeds now sit on. Returns true when the dynamics' state or the
  // sides changed (profile speeds do not enter the RHS), i.e. a cached RHS value is stale.
  bool Project(double t, OdeState& y, BoundSides* sides = nullptr) const;

  // Speed of a profile vehicle at time t; throws InvalidInput if not finite or negative.
  double ProfileSpeed(const OdeVehicle& veh, double t) const;

 private:
  Observation ObserveWith(Eigen::Index i, const OdeState& y, double v_leader, double v) const;

  const OdeScenario& sc_;
  Eigen::Index n_;
  const StageLaw* law_ = nullptr;
  std::vector<int> slots_;
};

}  // namespace accattack
