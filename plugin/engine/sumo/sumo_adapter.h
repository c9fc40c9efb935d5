#pragma once

#include <memory>
#include <string>
#include <vector>

#include "metrics/trajectory.h"

namespace accattack {

// One vehicle as SUMO reports it after a step.
struct SumoVehicleState {
  std::string id;
  std::string lane;
  double pos = 0.0;    // front bumper along the lane [m]
  double speed = 0.0;  // [m/s]
  double accel = 0.0;  // realised over the last step [m/s^2]
  bool has_leader = false;
  std::string leader;
  double spacing = 0.0;       // bumper-to-bumper to the leader [m] (getLeader gap + own minGap)
  double leader_speed = 0.0;  // [m/s]
};

// The only door to SUMO. Implementations include libsumo (embedded) or libtraci (socket);
// nothing else in the project sees their types. Every SUMO exception becomes
// SimulationError naming the call and the vehicle.
class SumoAdapter {
 public:
  virtual ~SumoAdapter() = default;
  // Loads a simulation; args as for the sumo binary, without the program name.
  virtual void Start(const std::vector<std::string>& args) = 0;
  virtual void Step() = 0;
  virtual double Time() = 0;  // current simulation time [s]
  virtual std::vector<std::string> VehicleIds() = 0;
  // State of a vehicle with its leader looked up to `leader_range` [m].
  virtual SumoVehicleState Read(const std::string& id, double leader_range) = 0;
  // The vehicle's speed is imposed from now on: safety checks off (SUMO-NOTES, speed mode).
  virtual void TakeOver(const std::string& id, int speed_mode) = 0;
  // Speed the vehicle has at the end of the next step [m/s].
  virtual void SetSpeed(const std::string& id, double speed) = 0;
  // Collisions detected in the last step.
  virtual std::vector<CollisionEvent> Collisions() = 0;
  virtual void Close() = 0;
};

// Embedded SUMO in this process (libsumo): one simulation per process.
std::unique_ptr<SumoAdapter> MakeEmbeddedSumo();

}  // namespace accattack
