#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "io/experiment.h"
#include "model/acc_controller.h"

namespace accattack {

// Who decides a vehicle's speed in the reference ODE engine.
enum class DriverKind {
  kAcc,      // an <acc> vehicle of the experiment: the run session's vehicle pipeline drives it
  kHuman,    // driven by SUMO's IDM in the SUMO engine: IdmAccel with its vType's parameters
  kProfile,  // a <profile> vehicle: speed prescribed as v(t)
};

const char* ToString(DriverKind kind);

// One vehicle of the single-lane string, with everything the dynamics need.
struct OdeVehicle {
  std::string id;
  std::string where;  // "file:line" of its <vehicle> in the route file
  std::string type;   // vType at departure (after an <acc setType>)
  DriverKind kind = DriverKind::kHuman;
  double length_m = 5.0;    // vType length [m], > 0
  double min_gap_m = 2.5;   // vType minGap [m], >= 0 (only enters SUMO's gap arithmetic)
  double decel_mps2 = 4.5;  // vType decel [m/s^2]: "hard braking" in summary.json counts beyond it
  // vType emergencyDecel [m/s^2] (SUMO's passenger default 9): no ACC vehicle brakes beyond it.
  double emergency_decel_mps2 = 9.0;
  double depart_pos_m = 0.0;      // front bumper at t = 0 [m]
  double depart_speed_mps = 0.0;  // speed at t = 0 [m/s]
  // kAcc: the experiment's controller (the session drives it; its speedMax bounds the state).
  // kHuman: the IDM (seed eq. 3.4-3.5) with SUMO's bounds as the actuator stage (accel,
  // max(decel, emergencyDecel), maxSpeed) and an unlimited sensor.
  std::shared_ptr<const AccController> controller;
  const SpeedProfile* profile = nullptr;  // kProfile
  double speed_max_mps = 0.0;  // upper speed bound (actuator speedMax / vType maxSpeed) [m/s]
  // kHuman: SUMO's IDM "stepping" [s] (default 0.25): SUMO integrates its IDM with
  // max(1, int(step / stepping + 0.5)) sub-steps, one at the default step of 0.1 s.
  double idm_stepping_s = 0.25;
};

// A single-lane string of vehicles on one edge, all departing at t = 0 (seed Section 4).
// Holds pointers into the Experiment it was made from, which must outlive it.
struct OdeScenario {
  std::string edge_id;
  std::string lane_id;
  double lane_length_m = 0.0;
  double lane_speed_mps = 0.0;
  // The lane's shape in the network's frame (its `shape` attribute) [m], >= 2 points.
  std::vector<std::array<double, 2>> lane_shape;
  std::vector<OdeVehicle> vehicles;  // front to back: vehicles[i - 1] leads vehicles[i]
};

// The point at `pos` [m] along the lane (the front bumper's centre) in the network's frame, as
// SUMO's getPosition computes it: pos scaled by the shape's length over the lane's length, then
// that offset along the shape's segments (MSLane::geometryPositionAtOffset). Without a shape
// (a scenario built in code): (pos, 0).
std::array<double, 2> LanePoint(const OdeScenario& sc, double pos);

// Sensor range of the human drivers: SUMO's car-following sees the leader on the same lane
// at any distance.
inline constexpr double kHumanSensorRange = 1e15;  // [m]

// Reads the SUMO config, route and net files the experiment names and builds the string.
// Throws InvalidInput (file:line, what is unsupported and why) for anything the ODE engine does
// not model identically to SUMO: several lanes or edges, flows, departures after t = 0,
// non-numeric departPos/departSpeed, stops, additional files, non-IDM humans, random speed
// factors, reaction times (actionStepLength), overlapping vehicles, attacks whose targets are
// chosen at departure (vType/share/count), ...
OdeScenario LoadOdeScenario(const Experiment& exp);

}  // namespace accattack
