#include "report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "report/figures.h"
#include "util/version.h"

namespace accattack {

namespace fs = std::filesystem;

FigureFiles DrawFigures(const std::vector<RunData>& runs, const std::vector<size_t>& bar_runs,
                        const fs::path& out_dir) {
  FindGnuplot();  // fail before drawing anything
  FigureFiles f;
  std::vector<RunData> attacked;
  for (const auto& r : runs) {
    f.speed.push_back(PlotSpeed(r, out_dir));
    f.displacement.push_back(PlotDisplacement(r, out_dir));
    if (r.attack_span) attacked.push_back(r);
  }
  if (attacked.size() >= 2) {
    f.speed_panel = PlotSpeedPanel(attacked, out_dir);
    f.displacement_panel = PlotDisplacementPanel(attacked, out_dir);
  }
  std::vector<RunData> bars, fuel{runs.front()};
  for (size_t i : bar_runs) {
    bars.push_back(runs.at(i));
    if (i != 0) fuel.push_back(runs.at(i));
  }
  if (!bars.empty()) f.asv = PlotAsvBars(bars, out_dir);
  if (fuel.size() >= 2) f.fuel = PlotFuelBars(fuel, out_dir);
  return f;
}

namespace {

std::string Fmt(const char* fmt, double x) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

double Get(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

std::string Rel(const fs::path& target, const fs::path& report) {
  return fs::relative(fs::absolute(target), fs::absolute(report).parent_path()).string();
}

}  // namespace

std::string FormatReport(const std::string& title, const std::vector<RunData>& runs,
                         const std::vector<ReportCaseInfo>& info, const FigureFiles& fig,
                         const fs::path& report_path, const std::string& command) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  md << "Produced by `" << command << "` with acc-attack " << kVersion;
  if (!runs.empty()) md << ", engine `" << runs.front().summary.value("engine", "?") << "`";
  md << ".\n\n";
  md << "Fuel is VT-Micro (eq. 4.2) over the whole run; ASV is eq. 4.1 over the experiment's "
        "window; percentages are the increase over `"
     << (runs.empty() ? "" : runs.front().name) << "`.\n\n";
  md << "| case | attack | ASV [m/s] | fuel ACC [L] | ACC vs ref | mean fuel [L] | mean vs ref | "
        "min speed ACC [m/s] | collisions | stealth analysis |\n";
  md << "|---|---|---:|---:|---:|---:|---:|---:|---|---|\n";
  double base_acc = NAN, base_mean = NAN;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& s = runs[i].summary;
    const std::string acc = AttackedVehicle(s);
    const double fa = acc.empty() ? NAN : Get(s["fuel_l"][acc]);
    const double fm = Get(s.value("fuel_mean_l", nlohmann::json()));
    if (i == 0) {
      base_acc = fa;
      base_mean = fm;
    }
    std::string col;
    for (const auto& c : s["collisions"]) {
      col += (col.empty() ? "" : "; ") + c["collider"].get<std::string>() + " hits " +
             c["victim"].get<std::string>() + " at " + Fmt("%.1f", c["time"].get<double>()) + " s";
    }
    const ReportCaseInfo ci = i < info.size() ? info[i] : ReportCaseInfo{};
    md << "| " << runs[i].name << " | " << (ci.attack.empty() ? "none" : ci.attack) << " | "
       << Fmt("%.4f", Get(s.value("asv_mps", nlohmann::json()))) << " | " << Fmt("%.4f", fa)
       << " | " << Fmt("%+.2f%%", 100.0 * (fa - base_acc) / base_acc) << " | "
       << Fmt("%.4f", fm) << " | " << Fmt("%+.2f%%", 100.0 * (fm - base_mean) / base_mean)
       << " | " << (acc.empty() ? "-" : Fmt("%.3f", Get(s["speed_min_mps"][acc]))) << " | "
       << (col.empty() ? "none" : col) << " | " << (ci.stealth.empty() ? "-" : ci.stealth)
       << " |\n";
  }
  md << "\nACC = the attacked ACC vehicle (" << (runs.empty() ? "" : AttackedVehicle(runs.back().summary))
     << "); mean fuel = mean over the ASV vehicles.\n\n## Figures\n\n";
  auto img = [&](const std::string& caption, const fs::path& base) {
    if (base.empty()) return;
    md << "### " << caption << "\n\n![" << caption << "](" << Rel(base.string() + ".png", report_path)
       << ")\n\n(SVG: `" << Rel(base.string() + ".svg", report_path) << "`)\n\n";
  };
  img("Speed profiles of the attacked runs (grey: attack active)", fig.speed_panel);
  img("Displacement profiles of the attacked runs (dots: collisions)", fig.displacement_panel);
  img("Average speed variation", fig.asv);
  img("Fuel consumption", fig.fuel);
  for (size_t i = 0; i < runs.size(); ++i) {
    img("Speed profile: " + runs[i].name, i < fig.speed.size() ? fig.speed[i] : fs::path());
    img("Displacement profile: " + runs[i].name,
        i < fig.displacement.size() ? fig.displacement[i] : fs::path());
  }
  return md.str();
}

std::string FormatDetectionSection(const std::vector<DetectionCase>& cases,
                                   const std::string& experiment) {
  std::ostringstream md;
  md << "\n## Detection\n\nThe same cases with sensor noise and in-the-loop detectors (" << experiment
     << "): the first alarm of each detector (\"none\": no alarm in the run), next to the case's "
        "stealth verdict. The rdc detector is a white-box reference (it evaluates the stealth "
        "conditions on the true measurement).\n\n";
  std::vector<std::string> detectors;
  for (const auto& c : cases) {
    if (c.summary.contains("detection")) {
      for (const auto& [id, d] : c.summary["detection"].items()) {
        if (std::find(detectors.begin(), detectors.end(), id) == detectors.end()) detectors.push_back(id);
      }
    }
  }
  md << "| case | stealth verdict | first collision [s] |";
  for (const auto& d : detectors) md << " " << d << " [s] |";
  md << "\n|---|---|---|";
  for (size_t i = 0; i < detectors.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& c : cases) {
    std::string collision = "none";
    if (c.summary.contains("collisions") && c.summary["collisions"].is_array()) {
      double first = INFINITY;
      for (const auto& col : c.summary["collisions"]) first = std::min(first, col.value("time", static_cast<double>(INFINITY)));
      if (std::isfinite(first)) {
        std::ostringstream s;
        s << first;
        collision = s.str();
      }
    }
    md << "| " << c.name << " | " << c.stealth << " | " << collision << " |";
    for (const auto& d : detectors) {
      std::string cell = "none";
      if (c.summary.contains("detection") && c.summary["detection"].contains(d)) {
        const auto& j = c.summary["detection"][d]["first_alarm_s"];
        if (j.is_number()) {
          std::ostringstream s;
          s << j.get<double>();
          cell = s.str();
        }
      }
      md << " " << cell << " |";
    }
    md << "\n";
  }
  return md.str();
}

namespace {
// The run of `name` with action `action`, or null.
const MitigationCase* FindRun(const std::vector<MitigationCase>& runs, const std::string& name,
                              const std::string& action) {
  for (const auto& r : runs) {
    if (r.name == name && r.action == action) return &r;
  }
  return nullptr;
}

double Metric(const MitigationCase* r, const char* key) {
  return r == nullptr ? NAN : Get(r->summary.value(key, nlohmann::json()));
}
// Fuel per distance over every vehicle of the run [L/100 km]: a stopped string burns little
// fuel in a fixed time, but much per kilometre.
double FuelPerDistance(const MitigationCase* r) {
  if (r == nullptr || !r->summary.contains("network")) return NAN;
  return Get(r->summary["network"].value("fuel_l_per_100km", nlohmann::json()));
}

// 1 - (with - base) / (without - base), "-" when the attack did no damage in M.
std::string Recovered(double with, double without, double base) {
  const double damage = without - base;
  if (!std::isfinite(damage) || !std::isfinite(with) || std::abs(damage) < 1e-9) return "-";
  return Fmt("%+.1f%%", 100.0 * (1.0 - (with - base) / damage));
}

std::string Collisions(const nlohmann::ordered_json& s) {
  std::string col;
  if (!s.contains("collisions")) return "none";
  for (const auto& c : s["collisions"]) {
    col += (col.empty() ? "" : ", ") + c["collider"].get<std::string>() + "->" +
           c["victim"].get<std::string>() + " @" + Fmt("%.1f", c["time"].get<double>()) + " s";
  }
  return col.empty() ? "none" : col;
}
}  // namespace

std::string FormatMitigationSection(const std::vector<MitigationCase>& runs,
                                    const std::string& experiment) {
  std::ostringstream md;
  std::string detectors, hold, clean;
  for (const auto& r : runs) {
    if (!r.summary.contains("mitigation")) continue;
    const auto& m = r.summary["mitigation"];
    for (const auto& d : m["detectors"]) detectors += (detectors.empty() ? "" : ", ") + d.get<std::string>();
    hold = Fmt("%g", Get(m["hold_s"]));
    clean = Fmt("%g", Get(m["clean_s"]));
    break;
  }
  md << "\n## Mitigation\n\nThe same cases with " << experiment << ": when " << detectors
     << " alarms, the attacked vehicle switches to a fallback (at least " << hold
     << " s; back after " << clean
     << " s without an alarm); the attack keeps running on its sensors. `none` is the same "
        "experiment without the mitigation. Recovered: the share of the attack's damage the "
        "action undid, 1 - (M - M_baseline) / (M_none - M_baseline), for M = ASV and M = fuel "
        "per distance (all vehicles, L/100 km), against the attack-free baseline without "
        "mitigation (negative: worse than no mitigation; above 100 %: better than the "
        "attack-free run). Mean fuel is the paper's (ASV vehicles, whole run): a string that "
        "stops burns less of it.\n\n";
  md << "| case | action | ASV [m/s] | mean fuel [L] | fuel [L/100 km] | collisions | "
        "first switch [s] | time in fallback [s] | switches back | ASV recovered | "
        "fuel/km recovered |\n";
  md << "|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
  const MitigationCase* base = FindRun(runs, "baseline", "none");
  for (const auto& r : runs) {
    const MitigationCase* none = FindRun(runs, r.name, "none");
    const double asv = Metric(&r, "asv_mps"), fuel = Metric(&r, "fuel_mean_l");
    const double per_km = FuelPerDistance(&r);
    std::string first = "-", in_fallback = "-", back = "-";
    if (r.summary.contains("mitigation")) {
      const auto& m = r.summary["mitigation"];
      first = m["first_switch_s"].is_number() ? Fmt("%g", Get(m["first_switch_s"])) : "none";
      in_fallback = Fmt("%.1f", Get(m["time_in_fallback_s"]));
      back = std::to_string(m["switches_back"].get<long>());
    }
    const bool with = r.action != "none";
    md << "| " << r.name << " | " << r.action << " | " << Fmt("%.4f", asv) << " | "
       << Fmt("%.4f", fuel) << " | " << Fmt("%.3f", per_km) << " | " << Collisions(r.summary)
       << " | " << first << " | "
       << in_fallback << " | " << back << " | "
       << (with ? Recovered(asv, Metric(none, "asv_mps"), Metric(base, "asv_mps")) : "-") << " | "
       << (with ? Recovered(per_km, FuelPerDistance(none), FuelPerDistance(base)) : "-")
       << " |\n";
  }
  return md.str();
}

std::string FormatLawSection(const std::vector<LawCase>& runs) {
  std::ostringstream md;
  md << "\n## Laws\n\nThe same cases with each law as the ACC vehicle's (the scenario's "
        "experiment.xml and experiment_law_*.xml; only the controller differs). Stealth: "
        "`check`'s verdict for the case's attack (set C, eq. 3.19; D, eq. 3.24). s_eq and string: "
        "the attacked vehicle's equilibrium spacing at the reference speed and the string "
        "stability criterion there (`check`; the nominal one for the baseline). Fuel per "
        "distance over all vehicles.\n\n";
  md << "| law | case | ASV [m/s] | mean fuel [L] | fuel [L/100 km] | collisions | stealth | "
        "s_eq [m] | string-stable |\n";
  md << "|---|---|---:|---:|---:|---|---|---:|---|\n";
  for (const auto& r : runs) {
    const MitigationCase m{r.name, "none", r.summary};
    md << "| " << r.law << " | " << r.name << " | " << Fmt("%.4f", Metric(&m, "asv_mps")) << " | "
       << Fmt("%.4f", Metric(&m, "fuel_mean_l")) << " | " << Fmt("%.3f", FuelPerDistance(&m))
       << " | " << Collisions(r.summary) << " | " << r.stealth << " | "
       << (std::isfinite(r.attacked_spacing_m) ? Fmt("%.2f", r.attacked_spacing_m) : "none")
       << " | " << r.string_stable << " |\n";
  }
  return md.str();
}

}  // namespace accattack
