#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "metrics/trajectory.h"
#include "model/junction.h"
#include "model/observation.h"

namespace accattack {

class SensorAttack;

// The simulator under a run (session/run_session.h), passive the way Drake's System is under
// its Simulator: an engine moves time and vehicles and answers what the session asks. It owns
// no loop, writes no file of acc-attack's and knows no detector or recorder, and of the attacks
// only what the session hands it (PlanAttacks: the ODE engine's switch instants). Vehicles
// are named by the session's slot index from their departure on (a leader too); ids appear
// only in events.
//
// One step, as the session drives it:
//   Advance() -> Events() (departures: Admit; arrivals, teleports: Leave) -> Read(slots)
//   -> [the session's vehicle pipeline] -> Command(slot, ...) for the vehicles it drives.

// What the session asks to be read of one vehicle (bits of SlotRead::what).
enum ReadBits : unsigned {
  kReadMotion = 1,   // speed, acceleration, time loss: every vehicle, every step
  kReadPlace = 2,    // lane and position (a trajectories.csv row, the supervisor stage)
  kReadLeader = 4,   // leader, spacing, leader speed (ACC vehicles, trajectories.csv rows)
  kReadControl = 8,  // next signal; with kReadPlace the distance to the lane's end (ACC vehicles)
  kReadEdge = 16,    // the edge (an attack triggered on an edge)
  kReadPosition = 32,  // x, y in the network's frame (the V2V channel's beacons)
};

struct SlotRead {
  int slot = 0;
  unsigned what = kReadMotion;
};

// One vehicle as the engine reports it after a step (the fields Read was asked for).
struct VehicleState {
  bool present = false;  // the engine had a state to report (false: e.g. in a teleport)
  bool valid = true;     // the state is usable (false: SUMO reported INVALID values)
  double speed = 0.0;    // [m/s]
  double accel = 0.0;    // realised over the last step [m/s^2]
  double time_loss = 0.0;  // SUMO's accumulated time loss [s] (NaN where the engine has none)
  std::string lane;      // kReadPlace
  double pos = 0.0;      // front bumper along the lane [m] (kReadPlace)
  // kReadLeader: leader and bumper-to-bumper spacing (SUMO: getLeader gap + own minGap).
  bool has_leader = false;
  // The leader's slot (with has_leader; every vehicle on the road departed into a slot). A slot
  // is reused after its vehicle left: the session tells its occupants apart.
  std::optional<int> leader;
  double spacing = 0.0;       // [m]
  double leader_speed = 0.0;  // [m/s]
  std::string edge;  // kReadEdge
  // kReadPosition: the front bumper's centre in the network's Cartesian frame [m] (SUMO's
  // getPosition; the ODE engine: the same point of its lane's shape at pos).
  double x = 0.0;
  double y = 0.0;
  // kReadControl
  double to_lane_end = 0.0;  // [m] from the front bumper to the end of its lane
  bool internal_lane = false;  // inside an intersection
  NextSignal signal;

  // The true observation of this vehicle (seed eq. 2.3: dv = v_leader - v).
  Observation Truth() const { return {spacing, leader_speed - speed, speed, has_leader}; }
};

// What happened in the last Advance (by id: the session asks SlotOf for the slots).
struct EngineEvents {
  std::vector<std::string> departed;  // in the order the engine inserted them
  std::vector<std::string> arrived;
  std::vector<std::string> teleported;  // started a teleport (jam, collision)
  std::vector<CollisionEvent> collisions;
};

// A speed the session imposes on a vehicle for the end of the next step.
struct SpeedCommand {
  double speed = 0.0;  // [m/s], >= 0
  // SUMO only: cap the command at the safe speed of the vehicle's own car-following model
  // (speed-mode bit 1): a supervisor outside the control law.
  bool safe_speed_cap = false;
};

// The vType facts the session needs of a vehicle at its departure [m/s^2].
struct VehicleLimits {
  double decel = 4.5;
  double emergency_decel = 9.0;
};

// Engines that integrate between samples (the ODE engine's rk4 and dopri5) evaluate the
// driven vehicles' control law at their stages through this: it is the session's vehicle
// pipeline without sensor noise, recording or detectors.
class StageLaw {
 public:
  virtual ~StageLaw() = default;
  // The applied acceleration [m/s^2] of slot `slot` for the true observation `truth` at time
  // t, with its attack on as its time-only schedule says at `schedule_t` (an instant of the
  // segment the integrator is in: attack windows never switch inside a segment).
  virtual double Accel(int slot, double t, double schedule_t, const Observation& truth) const = 0;
};

// A vehicle an engine departs at its start and knows before the run (the ODE engine's string).
struct StartDeparture {
  std::string id;
  std::string type;  // its vType, as TypeOf will report it at its departure
};

// What an engine reports at the end of a run, for summary.json.
struct EngineReport {
  std::string transport;  // SUMO: "embedded" or "traci"
  std::map<std::string, long> detector_vehicles;  // induction loop -> distinct vehicles
  // SUMO with <safety>: the output file of its SSM device, complete after Close (empty: none).
  std::filesystem::path ssm_file;
};

// What a controlled vehicle is doing, for an engine that shows it (sumo-gui colours it,
// docs/engines.md#sumo-gui-colours). A vehicle in several states shows the last one listed.
enum class VehicleMark : std::uint8_t { kNormal, kAttacked, kAlarm, kFallback };

class Engine {
 public:
  virtual ~Engine() = default;
  virtual const char* Name() const = 0;  // "sumo" or "ode" (summary.json "engine")
  virtual double StepLength() const = 0;  // the sampling step [s]
  // At most this many vehicles take part (for the output-size check before the run).
  virtual double VehicleEstimate() const = 0;
  // Up-front checks that need the run's end [s]; throws InvalidInput (before any folder).
  virtual void CheckRun(double end) const { (void)end; }
  // The vehicles it departs at its start, in departure order, if it knows them before the run
  // (else none: SUMO learns its departures step by step).
  virtual std::vector<StartDeparture> StartDepartures() const { return {}; }
  // Before the run, after CheckRun: the attack the session will assign to each of
  // StartDepartures() (same order; null: none), decided by the session's one assigner, for an
  // engine that plans around the attacks' switches. Throws InvalidInput for an attack the
  // engine cannot take (before any folder).
  virtual void PlanAttacks(const std::vector<const SensorAttack*>& attacks, double end) {
    (void)attacks;
    (void)end;
  }
  // Roads with junctions and signals: the session's junction stage applies.
  virtual bool HasJunctions() const = 0;
  // The realised speed may fall short of a command (SUMO's right of way, red lights, its
  // safe-speed cap): the session counts where it did.
  virtual bool MayOverrideCommands() const = 0;
  // The commanded speeds are what the vehicles drive (false: the engine integrates the law
  // between samples itself, through the StageLaw, and commands are ignored).
  virtual bool ObeysCommands() const { return true; }

  // Loads the scenario and starts the simulation (SUMO writes its own outputs under
  // `sumo_outputs`). `end` is the run's end [s]. Throws InvalidInput or SimulationError; the
  // session then removes its folder.
  virtual void Start(const std::filesystem::path& sumo_outputs, double end) = 0;
  // Simulation time before the first Advance [s].
  virtual double StartTime() = 0;
  // One step (the first call: the departures at the start time).
  virtual void Advance() = 0;
  virtual const EngineEvents& Events() = 0;
  // Departed vehicle `id` is slot `slot` from now on.
  virtual void Admit(int slot, const std::string& id) = 0;
  // The slot of admitted vehicle `id` (none: not admitted, or it left). The run's one id->slot
  // map, asked for events and the stepping API only, never per vehicle-step.
  virtual std::optional<int> SlotOf(const std::string& id) const = 0;
  // What Read will ask of the slot (ReadBits): engines reading by subscription subscribe.
  virtual void Watch(int slot, unsigned what) { (void)slot; (void)what; }
  virtual std::string TypeOf(int slot) = 0;
  virtual void SetType(int slot, const std::string& type) = 0;
  virtual VehicleLimits Limits(int slot) = 0;
  // The vehicle left (arrived, or teleported and so released): the slot may be reused.
  virtual void Leave(int slot) = 0;
  // The vehicle is given back to the engine's own driver model (after a teleport).
  virtual void Release(int slot) = 0;
  // Fills states[r.slot] for every request; `states` is sized by the session.
  virtual void Read(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states) = 0;
  virtual void Command(int slot, const SpeedCommand& command) = 0;
  // Engines that integrate between samples take the driven vehicles' law from `law` (which
  // outlives the run); others ignore it.
  virtual void SetStageLaw(const StageLaw* law) { (void)law; }
  // The engine shows vehicle marks (sumo-gui); the session then calls Mark when one changes.
  virtual bool ShowsMarks() const { return false; }
  virtual void Mark(int slot, VehicleMark mark) { (void)slot; (void)mark; }
  virtual void Close() = 0;
  virtual EngineReport Report() = 0;
};

}  // namespace accattack
