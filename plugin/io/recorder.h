#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "metrics/trajectory.h"
#include "model/acc_controller.h"
#include "model/observation.h"

namespace accattack {

// One vehicle at one recorded instant, as any engine reports it.
struct TrajectoryRow {
  double t = 0.0;        // [s]
  std::string vehicle;
  std::string lane;      // SUMO lane id ("" in engines without lanes)
  double pos = 0.0;      // front bumper position along the lane/road [m]
  double speed = 0.0;    // [m/s]
  double accel = 0.0;    // realised over the step ending at t [m/s^2]
  Observation truth;     // true spacing / relative speed to the leader
  std::optional<ControlStep> control;  // ACC vehicles: what the controller saw and did
};

// Per ACC vehicle counters over the run.
struct AccStats {
  long attacked_steps = 0;
  long nonfinite_perceived = 0;  // falsified samples replaced by the truth (NaN/inf)
};

// Observer of a run: streams trajectories.csv and keeps what metrics need in memory.
class RunRecorder {
 public:
  explicit RunRecorder(const std::filesystem::path& csv_path);

  void Record(const TrajectoryRow& row);
  // Keeps the first report of each (collider, victim) pair.
  void RecordCollision(const CollisionEvent& event);
  // Flushes and closes the CSV; throws SimulationError if writing failed.
  void Close();

  const Trajectory& trajectory() const { return trajectory_; }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  const std::map<std::string, AccStats>& acc_stats() const { return acc_stats_; }
  // Per ACC vehicle, the true observation (after the sensor range) of every step at which its
  // attack was active, in time order: what summary.json's "stealth" object is measured on.
  // Kept in memory (4 numbers per attacked step).
  const std::map<std::string, std::vector<Observation>>& attacked_observations() const {
    return attacked_observations_;
  }
  long rows() const { return rows_; }

 private:
  std::filesystem::path csv_path_;
  std::ofstream csv_;
  Trajectory trajectory_;
  std::vector<CollisionEvent> collisions_;
  std::map<std::string, AccStats> acc_stats_;
  std::map<std::string, std::vector<Observation>> attacked_observations_;
  long rows_ = 0;
  std::string line_;
};

}  // namespace accattack
