#include "engine/ode/string_dynamics.h"

#include <algorithm>
#include <cmath>

#include "pipeline/vehicle_pipeline.h"
#include "util/error.h"

namespace accattack {

namespace {
// SUMO's NUMERICAL_EPS_SPEED is 0.1 * NUMERICAL_EPS * TS with NUMERICAL_EPS = 0.001 [m/s per s].
constexpr double kSumoSpeedEpsFactor = 0.1 * 0.001;
}  // namespace

StringDynamics::StringDynamics(const OdeScenario& scenario)
    : sc_(scenario), n_(static_cast<Eigen::Index>(scenario.vehicles.size())) {}

OdeState StringDynamics::InitialState() const {
  OdeState y(2 * n_);
  for (Eigen::Index i = 0; i < n_; ++i) {
    y[i] = sc_.vehicles[i].depart_pos_m;
    y[n_ + i] = sc_.vehicles[i].depart_speed_mps;
  }
  return y;
}

Observation StringDynamics::ObserveWith(Eigen::Index i, const OdeState& y, double v_leader,
                                        double v) const {
  Observation obs;
  obs.v = v;
  if (i == 0) return obs;
  const OdeVehicle& lead = sc_.vehicles[i - 1];
  const double gap_min = sc_.vehicles[i].min_gap_m;
  // SUMO's arithmetic, so that euler matches it to the last bit: getLeader's gap
  // (leader back - own front - own minGap), plus minGap for the bumper-to-bumper spacing.
  obs.s = ((y[i - 1] - lead.length_m) - y[i] - gap_min) + gap_min;
  obs.dv = v_leader - v;
  obs.has_leader = true;
  return obs;
}

void StringDynamics::SetStageLaw(const StageLaw* law, std::vector<int> slots) {
  law_ = law;
  slots_ = std::move(slots);
}

Observation StringDynamics::Observe(Eigen::Index i, const OdeState& y) const {
  return ObserveWith(i, y, i > 0 ? y[n_ + i - 1] : 0.0, y[n_ + i]);
}

double StringDynamics::ProfileSpeed(const OdeVehicle& veh, double t) const {
  return veh.profile->SpeedAt(t);
}

void StringDynamics::SumoStep(double dt, const OdeState& y, const std::vector<double>& commanded,
                              OdeState& y_next) const {
  y_next.resize(2 * n_);
  for (Eigen::Index i = 0; i < n_; ++i) {
    const OdeVehicle& veh = sc_.vehicles[i];
    double v_next = 0.0;
    if (veh.kind == DriverKind::kHuman && std::isnan(commanded[static_cast<size_t>(i)])) {
      v_next = StepAccVehicle(*veh.controller, dt, Observe(i, y), nullptr, false).next_speed;
    } else {
      v_next = commanded[static_cast<size_t>(i)];  // as the SUMO engine imposes it
    }
    // MSVehicle::executeMove snaps |vNext| < NUMERICAL_EPS_SPEED = 0.1 * 0.001 * TS to 0 for
    // every vehicle (SUMO's guard against creeping in standing queues).
    if (std::abs(v_next) < kSumoSpeedEpsFactor * dt) v_next = 0.0;
    y_next[n_ + i] = v_next;
    y_next[i] = y[i] + v_next * dt;
  }
}

void StringDynamics::Derivative(double t, double schedule_t, const OdeState& y,
                                const BoundSides& sides, OdeState& dydt) const {
  double v_leader = 0.0;
  for (Eigen::Index i = 0; i < n_; ++i) {
    const OdeVehicle& veh = sc_.vehicles[i];
    if (veh.kind == DriverKind::kProfile) {
      const double v = ProfileSpeed(veh, t);
      dydt[i] = v;
      dydt[n_ + i] = 0.0;
      v_leader = v;
      continue;
    }
    const double v = y[n_ + i];
    const Observation obs = ObserveWith(i, y, v_leader, v);
    double a = veh.kind == DriverKind::kAcc
                   ? law_->Accel(slots_[static_cast<size_t>(i)], t, schedule_t, obs)
                   : StepAccVehicle(*veh.controller, 0.0, obs, nullptr, false).accel_applied;
    if ((sides[i] > 0 && a > 0.0) || (sides[i] < 0 && a < 0.0)) a = 0.0;
    dydt[i] = std::clamp(v, 0.0, veh.speed_max_mps);
    dydt[n_ + i] = a;
    v_leader = v;
  }
}

bool StringDynamics::Project(double t, OdeState& y, BoundSides* sides) const {
  bool changed = false;
  if (sides != nullptr && static_cast<Eigen::Index>(sides->size()) != n_) {
    sides->assign(n_, 0);
    changed = true;
  }
  for (Eigen::Index i = 0; i < n_; ++i) {
    const OdeVehicle& veh = sc_.vehicles[i];
    double& v = y[n_ + i];
    if (veh.kind == DriverKind::kProfile) {
      v = ProfileSpeed(veh, t);
      continue;
    }
    const double clamped = std::clamp(v, 0.0, veh.speed_max_mps);
    if (clamped != v) {
      v = clamped;
      changed = true;
    }
    if (sides != nullptr) {
      const signed char side = v <= 0.0 ? -1 : (v >= veh.speed_max_mps ? 1 : 0);
      if ((*sides)[i] != side) {
        (*sides)[i] = side;
        changed = true;
      }
    }
  }
  return changed;
}

}  // namespace accattack
