#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace accattack {

// What a SUMO scenario defines, read from its .sumocfg and route files without running SUMO:
// used to check vehicle ids before a run and by engines that need the initial state.
// SUMO's own files are read leniently (SUMO validates them); only what is used is interpreted.
struct SumoVType {
  std::string id;
  std::map<std::string, std::string> attributes;  // as written, e.g. "accel" -> "1.4"
  std::string where;                              // "file:line"
};

struct SumoVehicle {
  std::string id;
  std::string type;  // "DEFAULT_VEHTYPE" when not given
  std::map<std::string, std::string> attributes;  // depart, departPos, departSpeed, ...
  std::vector<std::string> route_edges;
  std::string where;
};

struct SumoScenario {
  std::filesystem::path config;
  std::filesystem::path net_file;
  std::vector<std::filesystem::path> route_files;
  std::vector<std::filesystem::path> additional_files;
  std::vector<SumoVehicle> vehicles;      // <vehicle> and <trip>, in file order
  std::map<std::string, SumoVType> vtypes;
  std::vector<std::string> flow_ids;      // <flow>: vehicles named "<flow id>.<n>"

  // True if the scenario can produce a vehicle with this id.
  bool Defines(const std::string& vehicle_id) const;
  const SumoVehicle* FindVehicle(const std::string& vehicle_id) const;
};

// Throws InvalidInput when the config or a route file is missing or malformed.
SumoScenario LoadSumoScenario(const std::filesystem::path& sumocfg);

}  // namespace accattack
