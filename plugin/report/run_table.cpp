#include "report/run_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "util/error.h"

namespace accattack {

std::vector<RunSummaryRow> ReadRunSummaries(const std::vector<std::filesystem::path>& dirs) {
  std::vector<RunSummaryRow> rows;
  for (const auto& d : dirs) {
    const auto file = d / "summary.json";
    std::ifstream in(file);
    if (!in) throw InvalidInput(d.string() + ": no summary.json (not a run folder?)");
    RunSummaryRow row;
    row.name = (d.filename().empty() ? d.parent_path() : d).filename().string();
    try {
      row.summary = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InvalidInput(file.string() + ": not valid JSON: " + e.what());
    }
    if (!row.summary.value("complete", false)) {
      throw InvalidInput(file.string() + ": the run is marked incomplete");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

std::string Fmt(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// The first ACC vehicle of a run (the attacked one in the paper's setting), or "".
std::string FirstAcc(const nlohmann::json& s) {
  if (!s.contains("acc_vehicles") || s["acc_vehicles"].empty()) return "";
  for (const auto& [id, v] : s["acc_vehicles"].items()) {
    if (!v["attack"].is_null()) return id;
  }
  return s["acc_vehicles"].begin().key();
}

double Number(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

std::string Percent(double x, double base) {
  if (!std::isfinite(x) || !std::isfinite(base) || base == 0.0) return "-";
  return Fmt("%+.2f%%", 100.0 * (x - base) / base);
}

}  // namespace

std::string FormatRunTable(const std::vector<RunSummaryRow>& runs, bool markdown) {
  const std::vector<std::string> header = {"run",         "ASV [m/s]", "fuel ACC [L]",
                                           "vs first",    "mean fuel [L]", "vs first",
                                           "min v ACC [m/s]", "collisions"};
  std::vector<std::vector<std::string>> cells;
  double base_acc = NAN, base_mean = NAN;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& s = runs[i].summary;
    const std::string acc = FirstAcc(s);
    const double asv = Number(s.value("asv_mps", nlohmann::json()));
    const double fuel_acc = acc.empty() ? NAN : Number(s["fuel_l"][acc]);
    const double fuel_mean = Number(s.value("fuel_mean_l", nlohmann::json()));
    const double vmin = acc.empty() ? NAN : Number(s["speed_min_mps"][acc]);
    if (i == 0) {
      base_acc = fuel_acc;
      base_mean = fuel_mean;
    }
    std::string col;
    for (const auto& c : s["collisions"]) {
      col += (col.empty() ? "" : ", ") + c["collider"].get<std::string>() + "->" +
             c["victim"].get<std::string>() + Fmt(" @%.1f s", c["time"].get<double>());
    }
    cells.push_back({runs[i].name, Fmt("%.4f", asv), Fmt("%.4f", fuel_acc),
                     Percent(fuel_acc, base_acc), Fmt("%.4f", fuel_mean),
                     Percent(fuel_mean, base_mean), Fmt("%.3f", vmin),
                     col.empty() ? "none" : col});
  }
  std::ostringstream out;
  if (markdown) {
    auto line = [&](const std::vector<std::string>& r) {
      out << "|";
      for (const auto& c : r) out << " " << c << " |";
      out << "\n";
    };
    line(header);
    out << "|";
    for (size_t i = 0; i < header.size(); ++i) out << (i == 0 ? "---|" : "---:|");
    out << "\n";
    for (const auto& r : cells) line(r);
    return out.str();
  }
  std::vector<size_t> width(header.size());
  for (size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& r : cells) width[c] = std::max(width[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& r) {
    for (size_t c = 0; c < r.size(); ++c) {
      const std::string pad(width[c] - r[c].size(), ' ');
      out << (c == 0 ? r[c] + pad : pad + r[c]) << (c + 1 < r.size() ? "  " : "\n");
    }
  };
  line(header);
  for (const auto& r : cells) line(r);
  return out.str();
}

}  // namespace accattack
