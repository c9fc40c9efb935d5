// The Safety section of report.md (issue 31): each case without and with the emergency-brake
// probe, its surrogate safety measures and the detectors' alarms before the brake.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "report/report.h"

namespace accattack {

namespace {

using Json = nlohmann::ordered_json;

std::string Fixed(const Json& j, const char* fmt) {
  if (!j.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, j.get<double>());
  return buf;
}

std::string Seconds(double t) {
  std::ostringstream s;
  s << std::round(t * 1e6) / 1e6;
  return s.str();
}

// "none", or the count and the first: "1 (v2->v1 @156.3 s)".
std::string Collisions(const Json& summary) {
  if (!summary.contains("collisions") || !summary["collisions"].is_array() ||
      summary["collisions"].empty()) {
    return "none";
  }
  const Json* first = nullptr;
  for (const auto& c : summary["collisions"]) {
    if (first == nullptr || c.value("time", INFINITY) < first->value("time", INFINITY)) first = &c;
  }
  return std::to_string(summary["collisions"].size()) + " (" + first->value("collider", "?") +
         "->" + first->value("victim", "?") + " @" + Seconds(first->value("time", NAN)) + " s)";
}

// A detector's first alarm if it came before `cutoff` (NaN: the whole run), else "none".
std::string AlarmBefore(const Json& summary, const std::string& detector, double cutoff) {
  if (!summary.contains("detection") || !summary["detection"].contains(detector)) return "-";
  const Json& j = summary["detection"][detector]["first_alarm_s"];
  if (!j.is_number() || (std::isfinite(cutoff) && j.get<double>() >= cutoff)) return "none";
  return Seconds(j.get<double>());
}

std::vector<std::string> Detectors(const std::vector<SafetyCase>& runs) {
  std::vector<std::string> out;
  for (const auto& c : runs) {
    if (!c.summary.contains("detection")) continue;
    for (const auto& [id, d] : c.summary["detection"].items()) {
      if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
    }
  }
  return out;
}

}  // namespace

std::string FormatSafetySection(const std::vector<SafetyCase>& runs, const std::string& experiment,
                                const std::string& probe) {
  std::ostringstream md;
  md << "\n## Safety\n\nEvery case with sensor noise, the detectors and the surrogate safety "
        "measures of "
     << experiment << ", without and with its emergency-brake probe (" << probe
     << "): the collisions (how many, and the first), the ACC vehicles' min TTC, TET and max "
        "DRAC (summary.json \"safety\", docs/metrics.md#safety-measures) and each detector's "
        "first alarm before the brake (\"none\": no alarm before it; the run without the probe "
        "is the same run up to the brake).\n\n";
  const std::vector<std::string> detectors = Detectors(runs);
  md << "| case | probe | collisions | min TTC [s] | TET [s] | max DRAC [m/s²] |";
  for (const auto& d : detectors) md << " " << d << " before brake [s] |";
  md << "\n|---|---|---|---|---|---|";
  for (size_t i = 0; i < detectors.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& c : runs) {
    const Json net = c.summary.contains("safety") ? c.summary["safety"]["network"] : Json::object();
    md << "| " << c.name << " | " << c.probe << " | " << Collisions(c.summary) << " | "
       << Fixed(net.value("min_ttc_s", Json()), "%.3f") << " | "
       << Fixed(net.value("tet_s", Json()), "%.1f") << " | "
       << Fixed(net.value("max_drac_mps2", Json()), "%.3f") << " |";
    for (const auto& d : detectors) md << " " << AlarmBefore(c.summary, d, c.brake_at_s) << " |";
    md << "\n";
  }
  return md.str();
}

}  // namespace accattack
