#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attack/expression.h"
#include "detect/detector.h"
#include "pipeline/mitigation.h"
#include "pipeline/sensor.h"
#include "io/attack_loader.h"
#include "io/sumo_scenario.h"
#include "metrics/metrics.h"
#include "metrics/safety.h"
#include "model/acc_controller.h"
#include "model/validate.h"

namespace accattack {

// Ranges of the experiment's run-level attributes (docs/experiments.md).
// <sumo step-length>: SUMO counts time in milliseconds, and a car-following step of more than
// 10 s is no longer a simulation of driving.
inline constexpr ValueRange kStepLengthRange{0.001, 10.0, false, false, "s"};
// <sumo end>, --end: at most kMaxTime_s (31.7 years), and at most kMaxRunSteps steps.
inline constexpr ValueRange kEndRange = kDurationRange;
inline constexpr long kMaxRunSteps = 1000000000;
// <sumo seed>: SUMO's --seed is a 32-bit int.
inline constexpr long kSumoSeedMin = -2147483648L;
inline constexpr long kSumoSeedMax = 2147483647L;
// <controller sensorRange> [m]: beyond any automotive radar's 250 m, with room for the paper's
// "always sees its leader" setting (1000 m).
inline constexpr ValueRange kSensorRangeRange{0.0, 10000.0, true, false, "m"};
// <output period>, --trajectory-period [s]: 0 (every step) up to the run's end.
ValueRange TrajectoryPeriodRange(double end_s);

// <controller id model ... />: a named ACC controller (law + actuator limits + sensor range).
struct ControllerSpec {
  std::string id;
  std::string model;  // OVRV, IDM, ACC, CACC, linear or expression
  std::shared_ptr<const AccController> controller;
  // supervisor="sumo": SUMO caps the imposed speed at the safe speed of the vehicle's own
  // car-following model (speed-mode bit 1), a collision-avoidance layer outside the control law
  // for network studies; "none" (default, the paper): the controller alone decides.
  bool sumo_supervisor = false;
  // beyondEmergencyDecel="error" (default): a vehicle of this controller that decelerates
  // beyond its vType's emergencyDecel stops the run (a physics violation); "count": counted
  // per vehicle in summary.json only (docs/experiments.md).
  bool refuse_beyond_emergency_decel = true;
  std::string where;
};

// Which vehicles an element (<acc>, <probe>) selects. Exactly one selector:
//   vehicles="id ..."  by id;  vType="t"  every vehicle of that vType;
//   share="0.2" seed="7"  a seeded share of all departures (the draw depends on seed and id).
struct VehicleSelector {
  std::vector<std::string> vehicles;
  std::string vtype;
  std::optional<double> share;  // [0, 1]: the share selector
  long seed = 0;

  // Does it select the vehicle `id` whose vType (at departure) is `vtype`?
  bool Selects(const std::string& id, const std::string& vtype) const;
};

// <acc .../>: which vehicles a controller drives (a VehicleSelector).
// setType="t" switches a selected vehicle to vType t at departure.
struct AccAssignment : VehicleSelector {
  std::string set_type;
  std::string controller;
  std::string where;
};

// <probe vehicles|vType|share [seed] at decel [until]/>: the emergency-brake probe
// (docs/experiments.md#probe). From the first sample at or after `at` the selected vehicles
// (whatever drives them: a profile, an ACC controller or SUMO's own model) brake at constant
// deceleration `decel` down to `until`, then hold that speed to the end of the run.
struct ProbeSpec {
  VehicleSelector select;
  double at_s = 0.0;        // [s], in [0, end)
  double decel_mps2 = 0.0;  // [m/s^2], in (0, 100]
  double until_mps = 0.0;   // [m/s], >= 0 (default 0: standstill)
  std::string where;

  // The speed [m/s] `elapsed_s` seconds after the probe took hold of a vehicle that drove
  // v_at_mps then: min(v_at, max(until, v_at - decel * elapsed)). A vehicle already at or below
  // `until` keeps its speed.
  double SpeedAfter(double v_at_mps, double elapsed_s) const;
};
// <probe decel> [m/s^2]: beyond any tyre's grip (about 10 m/s^2 on dry asphalt), with room.
inline constexpr ValueRange kProbeDecelRange{0.0, 100.0, true, false, "m/s^2"};

// <output trajectories="all|acc|attacked|none" period="0.1"/>: what trajectories.csv holds.
enum class TrajectoryFilter { kAll, kAcc, kAttacked, kNone };
struct OutputSpec {
  TrajectoryFilter trajectories = TrajectoryFilter::kAll;
  double period = 0.0;  // sampling period of trajectories.csv [s]; 0 = every step
};
TrajectoryFilter ParseTrajectoryFilter(const std::string& text);  // throws InvalidInput

// <profile vehicles speed/>: these vehicles follow a prescribed speed v(t) [m/s].
struct SpeedProfile {
  std::vector<std::string> vehicles;
  std::shared_ptr<const Expression> speed;  // expression in t
  // beacons="true": it sends V2V beacons (its speed and acceleration) that its followers'
  // cooperative laws (CACC) receive, as a CACC platoon leader would.
  bool beacons = false;
  std::string where;

  // v(t) [m/s]; throws InvalidInput (where, t, value) unless it is finite and >= 0. The one
  // check of a profile's value, wherever it is evaluated.
  double SpeedAt(double t) const;
};

// <metrics asvVehicles asvBegin asvEnd referenceSpeed/> (seed eq. 4.1).
struct MetricsSpec {
  std::vector<std::string> asv_vehicles;
  double asv_begin = 0.0;       // t1 [s]
  double asv_end = 0.0;         // t2 [s], > t1
  double reference_speed = 0.0; // v* [m/s]
  std::string where;
};

// A vehicle id written in the experiment or attack file, and where.
struct VehicleMention {
  std::string vehicle;
  std::string where;
};

struct Experiment {
  std::filesystem::path file;
  std::filesystem::path sumo_config;
  // <sumo additional="a.xml b.xml">: loaded after the config's own additional files (e.g. a
  // vType for setType), so an installed scenario runs unchanged.
  std::vector<std::filesystem::path> sumo_additional;
  // What the SUMO files define (read once, by the loader; engines use it, never re-read).
  std::shared_ptr<const SumoScenario> scenario;
  double step_length = 0.1;  // [s], > 0
  double end = 0.0;          // [s], > 0
  long seed = 42;            // SUMO's --seed
  std::map<std::string, ControllerSpec> controllers;
  std::vector<AccAssignment> acc;
  std::vector<SpeedProfile> profiles;
  // <probe>s: emergency brakes of chosen vehicles (the first that selects a vehicle applies).
  std::vector<ProbeSpec> probes;
  AttackSet attacks;
  std::optional<MetricsSpec> metrics;
  OutputSpec output;
  // <fuel speedMax accelMin accelMax/>: the VT-Micro envelope (default: Ahn et al. 2002's).
  FuelEnvelope fuel;
  // <noise>: Gaussian sensor noise on every ACC vehicle's true spacing and relative speed.
  SensorNoise noise;
  // <detector>s: run on every ACC vehicle in every engine (summary.json "detection").
  std::vector<DetectorSpec> detectors;
  // <mitigation>: what an alarm of the named detectors switches an ACC vehicle to
  // (pipeline/mitigation.h, docs/mitigation.md). Absent: no decision but the own law.
  std::optional<MitigationSpec> mitigation;
  // <safety ttc drac pet range>: surrogate safety measures on every ACC vehicle (summary.json
  // "safety", trajectories.csv ttc_s) and, on SUMO, its SSM device (docs/metrics.md).
  std::optional<SafetyThresholds> safety;
  // <safety ssm>: SUMO's SSM device on SUMO runs with <safety> (false: acc-attack's own measures
  // only, no sumo/ssm.xml). Absent: on when every <acc> names its vehicles by id, off with a
  // vType or share rule (the device would go on every vehicle; docs/metrics.md).
  std::optional<bool> safety_ssm;
  std::vector<VehicleMention> mentions;  // every vehicle id named, for the scenario check
  std::vector<VehicleMention> vtypes_named;  // every vType named (<acc vType/setType>)
  // Vehicle ids named that the scenario reader could not confirm because a SUMO file could not
  // be read up front (SumoScenario::unread): the run reports those that never depart.
  std::vector<VehicleMention> unverified_vehicles;
  // How many mentions and named vTypes come from the experiment file itself (the rest from
  // its attacks), so ReplaceAttacks can drop those of the old attacks.
  size_t mentions_without_attacks = 0;
  size_t vtypes_without_attacks = 0;

  // Controller of an ACC vehicle named by id, or null (rules by vType or share are resolved at
  // departure with AccRuleFor).
  const AccController* ControllerFor(const std::string& vehicle) const;
  // The first <acc> rule selecting this vehicle, or null.
  const AccAssignment* AccRuleFor(const std::string& vehicle, const std::string& vtype) const;
  const SpeedProfile* ProfileFor(const std::string& vehicle) const;
  // The first <probe> selecting this vehicle (its vType at departure), or null.
  const ProbeSpec* ProbeFor(const std::string& vehicle, const std::string& vtype) const;
};

// Loads an experiment file. `attacks_override` replaces the file named by <attacks>.
// Throws InvalidInput (file:line, value, expectation) on any problem, including vehicles
// the SUMO scenario does not define.
Experiment LoadExperiment(const std::filesystem::path& file,
                          const std::optional<std::filesystem::path>& attacks_override = {},
                          const std::map<std::string, double>& constants = {});

// Checks the experiment's <mitigation> against its detectors and controllers: the fusion's
// crosscheck detector exists (and its index is set), the action can be made from every
// controller (the conservative action maps the law's gaps). Throws InvalidInput with the
// element's file:line. LoadExperiment calls it; so does whoever changes the action.
void CheckMitigation(Experiment& exp);
// Sets the <mitigation>'s action (a study's <mitigationActions>, reproduce) and checks it.
void SetMitigationAction(Experiment& exp, FallbackKind action);

// Replaces the experiment's attacks (e.g. attacks built in code, the Python API) and checks
// them as LoadExperiment checks an attack file: named vehicles exist in the scenario and are
// ACC vehicles. Throws InvalidInput.
void ReplaceAttacks(Experiment& exp, AttackSet attacks);

}  // namespace accattack
