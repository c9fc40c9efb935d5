#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attack/expression.h"
#include "io/attack_loader.h"
#include "model/acc_controller.h"

namespace accattack {

// <controller id model ... />: a named ACC controller (law + actuator limits + sensor range).
struct ControllerSpec {
  std::string id;
  std::string model;  // "OVRV" or "IDM"
  std::shared_ptr<const AccController> controller;
  std::string where;
};

// <acc vehicles controller/>: these vehicles are driven by that controller.
struct AccAssignment {
  std::vector<std::string> vehicles;
  std::string controller;
  std::string where;
};

// <profile vehicles speed/>: these vehicles follow a prescribed speed v(t) [m/s].
struct SpeedProfile {
  std::vector<std::string> vehicles;
  std::shared_ptr<const Expression> speed;  // expression in t
  std::string where;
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
  double step_length = 0.1;  // [s], > 0
  double end = 0.0;          // [s], > 0
  long seed = 42;            // SUMO's --seed
  std::map<std::string, ControllerSpec> controllers;
  std::vector<AccAssignment> acc;
  std::vector<SpeedProfile> profiles;
  AttackSet attacks;
  std::optional<MetricsSpec> metrics;
  std::vector<VehicleMention> mentions;  // every vehicle id named, for the scenario check

  // Controller of an ACC vehicle, or null.
  const AccController* ControllerFor(const std::string& vehicle) const;
  const SpeedProfile* ProfileFor(const std::string& vehicle) const;
};

// Loads an experiment file. `attacks_override` replaces the file named by <attacks>.
// Throws InvalidInput (file:line, value, expectation) on any problem, including vehicles
// the SUMO scenario does not define.
Experiment LoadExperiment(const std::filesystem::path& file,
                          const std::optional<std::filesystem::path>& attacks_override = {},
                          const std::map<std::string, double>& constants = {});

}  // namespace accattack
