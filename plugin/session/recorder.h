#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/measured_stealth.h"
#include "detect/detection.h"
#include "metrics/metrics.h"
#include "metrics/safety.h"
#include "metrics/trajectory.h"
#include "model/acc_controller.h"
#include "model/observation.h"
#include "pipeline/mitigation.h"
#include "pipeline/vehicle_pipeline.h"

namespace accattack {

class SensorAttack;

// One vehicle at one recorded instant, as any engine reports it. It refers to the strings of
// the slot and the engine's state (no copy per sample): valid while they are.
struct TrajectoryRow {
  double t = 0.0;          // [s]
  std::string_view vehicle;
  std::string_view lane;   // SUMO lane id ("" in engines without lanes)
  double pos = 0.0;        // front bumper position along the lane/road [m]
  double speed = 0.0;      // [m/s]
  double accel = 0.0;      // realised over the step ending at t [m/s^2]
  Observation truth;       // true spacing / relative speed to the leader
  std::optional<ControlStep> control;  // ACC vehicles: what the controller saw and did
  // nonFiniteAccel="hold" on an engine integrating between samples: the law was non-finite
  // (and held) at a stage of the last step's integration though finite at its sample.
  bool stage_nonfinite_accel = false;
  // The ACC vehicle's controller and attack, as assigned at its departure.
  const AccController* controller = nullptr;
  const SensorAttack* attack = nullptr;
  // The supervisor (SUMO's safe speed) realised a lower speed than the controller commanded.
  bool supervisor_intervened = false;
  // Junction rules: SUMO realised a lower speed than commanded for a vehicle without a
  // supervisor (a red light or right of way it enforced), and the junction stage capped the
  // command for a red or yellow signal ahead.
  bool sumo_override = false;
  bool junction_braking = false;
  bool junction_supervised = false;  // unsupervised, but near a junction: SUMO's safe speed on
  bool supervised = false;  // the vehicle's controller has supervisor="sumo"
  // Realised deceleration over the step ending at t beyond the vType's emergencyDecel.
  bool beyond_emergency_decel = false;
  bool leader_changed = false;  // another leader than at the last step (a new radar track)
  // <mitigation>: the ACC vehicle's decision stage at this step (null: no mitigation).
  const MitigationOutcome* mitigation = nullptr;
  // <detector>: the ACC vehicle's detectors after this step (null: none); what each read
  // (Detector::BeaconsRead) is valid during the step (RunOptions::on_row).
  const DetectorBank* detectors = nullptr;
  // An ACC vehicle whose law reads no beacons: the newest beacon its crosscheck detector's
  // observer link received, while at most kObservedBeaconTimeout old (not received: none).
  V2vInput observed_beacon;
};

// Per ACC vehicle counters over the run.
struct AccStats {
  long attacked_steps = 0;
  long nonfinite_perceived = 0;  // falsified samples replaced by the truth (NaN/inf)
  long nonfinite_accel = 0;  // steps the law's acceleration was NaN/inf at the sample or a stage
  long supervisor_interventions = 0;  // steps the supervisor overrode the controller
  long sumo_overrides = 0;            // unsupervised: steps SUMO's junction rules overrode it
  long junction_braking_steps = 0;    // steps the junction stage braked for a signal
  long junction_supervised_steps = 0; // unsupervised: steps with SUMO's safe speed near a junction
  long safe_speed_capped_steps = 0;   // steps the law's own safe-speed cap bound (sumoSemantics)
  long beyond_emergency_decel_steps = 0;  // steps decelerating beyond the vType's emergencyDecel
  bool supervised = false;
  const AccController* controller = nullptr;  // as assigned at departure
  const SensorAttack* attack = nullptr;
  std::optional<MitigationStats> mitigation;  // <mitigation>: switches, time in fallback
  std::optional<SafetyTally> safety;  // <safety>: TTC, TET, TIT, DRAC (metrics/safety.h)
};

// Per vehicle aggregates over its whole life, kept for every vehicle (also those whose rows
// are not written): fuel is the same trapezoidal VT-Micro integral as FuelLitres.
struct VehicleAggregate {
  std::string type;            // vType ("" if the engine does not know)
  double depart = NAN;         // first sample [s]
  double arrive = NAN;         // arrival [s] (NaN: still running at the end or removed)
  double last_t = NAN;         // last sample [s]
  double fuel_l = 0.0;         // [L]
  double distance_m = 0.0;     // integral of the speed [m]
  double min_speed = INFINITY; // [m/s]
  double time_loss_s = NAN;    // SUMO's time loss at the last sample [s]
  long samples = 0;
  long hard_braking_steps = 0;  // steps braking harder than the vType's decel
  long fuel_extrapolated_samples = 0;  // samples outside the VT-Micro envelope (clamped)
  bool teleported = false;
  // Set at a teleport: the next sample is not integrated with the one before (the vehicle was
  // moved, not driven, in between).
  bool restart = false;
  // State of the running integrals.
  double last_v = 0.0, last_rate = 0.0;
};

// Everything recorded of one vehicle: held by its slot while it drives, then by the
// recorder (RunRecorder::Finish) until the summary is built.
struct VehicleRecord {
  VehicleAggregate agg;
  std::optional<AccStats> acc;  // ACC vehicles, from their first control sample
  // Attacked ACC vehicles: the measured stealth of their attack, sample by sample.
  std::optional<StealthTally> stealth;
  VehicleSeries* series = nullptr;  // the full series (ASV vehicles only), owned by the recorder
};

// Observer of a run: streams trajectories.csv and keeps what metrics need. Per-sample work
// takes the vehicle's record by reference (the session's slot): no look-up by id.
class RunRecorder {
 public:
  // Fuel is integrated with speeds and accelerations clamped into `fuel_envelope`.
  // `alarm_columns`: detector ids, one column alarm_<id> each (1/0 on ACC rows).
  // `fallback_column`: a column `fallback` (1/0 on ACC rows: in a mitigation's fallback).
  // `safety` (<safety>): each ACC vehicle's safety measures and a last column `ttc_s` (its true
  // TTC, empty when not closing within the range). An empty `csv_path` writes no file (the run
  // is kept in memory).
  explicit RunRecorder(const std::filesystem::path& csv_path, FuelEnvelope fuel_envelope = {},
                       const std::vector<std::string>& alarm_columns = {},
                       bool fallback_column = false,
                       std::optional<SafetyThresholds> safety = std::nullopt);

  // Keep full in-memory series (for ASV) only for these vehicles (none: an empty list);
  // default: every vehicle.
  void KeepSeriesOnlyFor(std::vector<std::string> vehicles);
  // The series to keep for vehicle `id`, or null (call once, at its departure).
  VehicleSeries* SeriesFor(const std::string& id);

  // Records a sample of the vehicle whose record is `r`; `write_row` false keeps it out of
  // trajectories.csv (filter/period). `alarms`: one flag per alarm column (ACC rows of runs
  // with detectors), else null.
  void Record(const TrajectoryRow& row, VehicleRecord& r, bool write_row = true,
              const std::vector<std::uint8_t>* alarms = nullptr);
  // The same for callers without slots (tests, offline use): the record is found by id.
  void Record(const TrajectoryRow& row, bool write_row = true,
              const std::vector<std::uint8_t>* alarms = nullptr);
  // A vehicle's record is complete (it left, or the run ended): kept for the summary.
  void Finish(const std::string& id, VehicleRecord&& r);
  // Takes back the finished record of `id` (a vehicle that departs again under its id).
  std::optional<VehicleRecord> Reopen(const std::string& id);
  // Keeps the first report of each (collider, victim) pair.
  void RecordCollision(const CollisionEvent& event);
  // Flushes and closes the CSV and finishes the records kept by id; throws SimulationError if
  // writing failed.
  void Close();

  const Trajectory& trajectory() const { return trajectory_; }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  // Finished records, by vehicle id (every vehicle after Close).
  const std::map<std::string, VehicleRecord>& vehicles() const { return finished_; }
  long rows() const { return rows_; }
  const FuelEnvelope& fuel_envelope() const { return fuel_envelope_; }
  const std::optional<SafetyThresholds>& safety() const { return safety_; }
  // Samples whose speed or acceleration lay outside the fuel envelope, over all vehicles.
  long fuel_extrapolated_samples() const { return fuel_extrapolated_; }
  // Speed statistics over all recorded vehicle-samples.
  long speed_samples() const { return speed_n_; }
  double speed_mean() const { return speed_n_ ? speed_sum_ / static_cast<double>(speed_n_) : NAN; }
  double speed_std() const;

 private:
  void Aggregate(const TrajectoryRow& row, VehicleRecord& r);
  void WriteRow(const TrajectoryRow& row, const std::vector<std::uint8_t>* alarms);

  std::filesystem::path csv_path_;
  FuelEnvelope fuel_envelope_;
  long fuel_extrapolated_ = 0;
  std::ofstream csv_;
  Trajectory trajectory_;
  std::vector<CollisionEvent> collisions_;
  std::map<std::string, VehicleRecord> finished_;
  std::map<std::string, VehicleRecord, std::less<>> by_id_;  // Record(row) without slots
  long rows_ = 0;
  size_t alarm_columns_ = 0;
  bool fallback_column_ = false;
  std::optional<SafetyThresholds> safety_;
  std::string line_;
  bool keep_all_series_ = true;
  std::vector<std::string> keep_series_;
  long speed_n_ = 0;
  double speed_sum_ = 0.0, speed_sq_sum_ = 0.0;
};

}  // namespace accattack
