#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace accattack {

// One vehicle's path for plotting.
struct PlotSeries {
  std::vector<double> t;             // [s]
  std::vector<double> speed;         // [m/s]
  std::vector<double> displacement;  // distance travelled from the vehicle's start position + that position [m]
};

// What the figures need from one finished run folder (trajectories.csv + summary.json).
struct RunData {
  std::string name;  // folder name
  std::filesystem::path dir;
  std::vector<std::string> vehicles;  // ordered from the front of the string (largest start position)
  std::map<std::string, PlotSeries> series;
  // [begin, end) of attack activity over all ACC vehicles [s], from the attack_active column.
  std::optional<std::pair<double, double>> attack_span;
  nlohmann::json summary;
};

// Reads a run folder. Throws InvalidInput naming the file when it is missing or malformed.
RunData ReadRunData(const std::filesystem::path& dir);

}  // namespace accattack
