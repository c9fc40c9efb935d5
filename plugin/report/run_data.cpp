#include "report/run_data.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "report/run_table.h"
#include "util/csv.h"
#include "util/error.h"

namespace accattack {

namespace {
double ParseDouble(std::string_view cell, const std::filesystem::path& file, long line) {
  double x = 0.0;
  const auto [p, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), x);
  if (ec != std::errc() || p != cell.data() + cell.size()) {
    throw InvalidInput(file.string() + ":" + std::to_string(line) + ": '" + std::string(cell) +
                       "' is not a number");
  }
  return x;
}
}  // namespace

RunData ReadRunData(const std::filesystem::path& dir) {
  RunData run;
  run.dir = dir;
  const auto summaries = ReadRunSummaries({dir});
  run.name = summaries[0].name;
  run.summary = summaries[0].summary;

  const auto csv_path = dir / "trajectories.csv";
  std::ifstream in(csv_path);
  if (!in) throw InvalidInput(dir.string() + ": no trajectories.csv");
  CsvReader reader(in, csv_path);
  std::vector<std::string> header;
  reader.Next(header);
  auto col = [&](std::string_view name) -> size_t {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      throw InvalidInput(csv_path.string() + ":1: no column '" + std::string(name) + "'");
    }
    return static_cast<size_t>(it - header.begin());
  };
  const size_t ct = col("time"), cv = col("vehicle"), cl = col("lane"), cp = col("pos_m"),
               cs = col("speed_mps"), ca = col("attack_active");
  std::map<std::string, std::string> last_lane;
  std::map<std::string, double> last_pos, start_pos;
  double first_attack = 0.0, last_attack = 0.0;
  bool any_attack = false;
  std::vector<std::string> cells;
  while (reader.Next(cells)) {
    const long n = reader.line();
    if (cells.size() != header.size()) {
      throw InvalidInput(csv_path.string() + ":" + std::to_string(n) + ": " +
                         std::to_string(cells.size()) + " cells, expected " +
                         std::to_string(header.size()));
    }
    const std::string id(cells[cv]);
    const double t = ParseDouble(cells[ct], csv_path, n);
    const double pos = ParseDouble(cells[cp], csv_path, n);
    const double v = ParseDouble(cells[cs], csv_path, n);
    PlotSeries& s = run.series[id];
    double x = pos;
    if (s.t.empty()) {
      start_pos[id] = pos;
    } else {
      // Same lane: follow the position; lane change: integrate the speed over the step.
      const double dx = (std::string(cells[cl]) == last_lane[id]) ? pos - last_pos[id]
                                                                  : v * (t - s.t.back());
      x = s.displacement.back() + dx;
    }
    s.t.push_back(t);
    s.speed.push_back(v);
    s.displacement.push_back(x);
    last_lane[id] = std::string(cells[cl]);
    last_pos[id] = pos;
    if (cells[ca] == "1") {
      if (!any_attack) first_attack = t;
      last_attack = t;
      any_attack = true;
    }
  }
  // The last attacked sample controls the step after it: the window closes one step later.
  double step = 0.0;
  for (const auto& [id, s] : run.series) {
    if (s.t.size() >= 2) {
      step = s.t[1] - s.t[0];
      break;
    }
  }
  if (any_attack) run.attack_span = std::make_pair(first_attack, last_attack + step);
  for (const auto& [id, s] : run.series) run.vehicles.push_back(id);
  std::stable_sort(run.vehicles.begin(), run.vehicles.end(),
                   [&](const std::string& a, const std::string& b) {
                     return start_pos[a] > start_pos[b];
                   });
  return run;
}

}  // namespace accattack
