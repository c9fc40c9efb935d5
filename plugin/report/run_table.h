#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace accattack {

// One finished run folder, as the table and the report read it.
struct RunSummaryRow {
  std::string name;  // folder name, e.g. "case3"
  nlohmann::json summary;
};

// Reads DIR/summary.json of each folder. Throws InvalidInput naming the folder when it is
// missing, unparsable, marked incomplete, or not a summary of this project (CheckRunSummary).
std::vector<RunSummaryRow> ReadRunSummaries(const std::vector<std::filesystem::path>& dirs);

// Throws InvalidInput (file, key, value, what was expected) unless `summary` has the keys the
// table, plot and report read, with values of their types: tool "acc-attack", asv_mps and
// fuel_mean_l numbers or null, fuel_l and speed_min_mps numbers by vehicle, acc_vehicles with
// their attack ids, collisions with collider, victim and time.
void CheckRunSummary(const nlohmann::json& summary, const std::filesystem::path& file);

// A fixed-width text table: run, ASV, fuel of the first ACC vehicle and mean fuel with their
// change over the first run, minimum speed of that vehicle, collisions. With markdown=true a
// GitHub-flavoured Markdown table with the same columns.
std::string FormatRunTable(const std::vector<RunSummaryRow>& runs, bool markdown = false);

}  // namespace accattack
