#include "report/run_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "util/error.h"

namespace accattack {

namespace {

std::string Shown(const nlohmann::json& v) {
  std::string s = v.dump();
  return s.size() > 80 ? s.substr(0, 80) + "..." : s;
}

[[noreturn]] void Refuse(const std::filesystem::path& file, const std::string& key,
                         const nlohmann::json* value, const char* expected) {
  throw InvalidInput(file.string() + ": \"" + key + "\" " +
                     (value ? "is " + Shown(*value) : std::string("is missing")) + ", expected " +
                     expected + " (not a summary.json acc-attack wrote?)");
}

const nlohmann::json* Member(const nlohmann::json& j, const std::string& key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

// An object whose values are numbers (or null: a value JSON cannot hold, NaN or inf).
void CheckNumberMap(const std::filesystem::path& file, const nlohmann::json& s, const char* key) {
  const nlohmann::json* m = Member(s, key);
  if (m == nullptr || !m->is_object()) Refuse(file, key, m, "an object of numbers by vehicle");
  for (const auto& [id, v] : m->items()) {
    if (!v.is_number() && !v.is_null()) Refuse(file, std::string(key) + "." + id, &v, "a number");
  }
}

}  // namespace

void CheckRunSummary(const nlohmann::json& s, const std::filesystem::path& file) {
  if (!s.is_object()) Refuse(file, "(top level)", &s, "an object");
  const nlohmann::json* tool = Member(s, "tool");
  if (tool == nullptr || *tool != "acc-attack") Refuse(file, "tool", tool, "\"acc-attack\"");
  for (const char* key : {"asv_mps", "fuel_mean_l"}) {
    const nlohmann::json* v = Member(s, key);
    if (v == nullptr || !(v->is_number() || v->is_null())) Refuse(file, key, v, "a number or null");
  }
  CheckNumberMap(file, s, "fuel_l");
  CheckNumberMap(file, s, "speed_min_mps");
  const nlohmann::json* acc = Member(s, "acc_vehicles");
  if (acc == nullptr || !acc->is_object()) Refuse(file, "acc_vehicles", acc, "an object by vehicle");
  for (const auto& [id, v] : acc->items()) {
    const nlohmann::json* attack = v.is_object() ? Member(v, "attack") : nullptr;
    if (attack == nullptr || !(attack->is_string() || attack->is_null())) {
      Refuse(file, "acc_vehicles." + id + ".attack", attack, "an attack id or null");
    }
  }
  const nlohmann::json* col = Member(s, "collisions");
  if (col == nullptr || !col->is_array()) Refuse(file, "collisions", col, "an array");
  for (size_t i = 0; i < col->size(); ++i) {
    const nlohmann::json& c = (*col)[i];
    const std::string at = "collisions[" + std::to_string(i) + "]";
    if (!c.is_object()) Refuse(file, at, &c, "an object");
    for (const char* k : {"collider", "victim"}) {
      if (!c.contains(k) || !c[k].is_string()) Refuse(file, at + "." + k, Member(c, k), "a vehicle id");
    }
    if (!c.contains("time") || !c["time"].is_number()) Refuse(file, at + ".time", Member(c, "time"), "a time [s]");
  }
}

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
    if (!row.summary.is_object()) Refuse(file, "(top level)", &row.summary, "an object");
    const nlohmann::json* complete = Member(row.summary, "complete");
    if (complete != nullptr && *complete == false) {
      throw InvalidInput(file.string() + ": the run is marked incomplete");
    }
    if (complete == nullptr || *complete != true) Refuse(file, "complete", complete, "true (a finished run)");
    CheckRunSummary(row.summary, file);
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
