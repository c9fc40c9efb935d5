#pragma once

#include <filesystem>
#include <map>
#include <cmath>
#include <string>
#include <vector>

#include "report/run_data.h"

namespace accattack {

// Figures for a set of runs, as `acc-attack plot` and `reproduce` draw them.
struct FigureFiles {
  std::vector<std::filesystem::path> speed;         // one per run (base paths, no extension)
  std::vector<std::filesystem::path> displacement;  // one per run
  std::filesystem::path speed_panel, displacement_panel;  // empty if fewer than 2 attacked runs
  std::filesystem::path asv, fuel;                        // empty if not drawn
};

// Draws every figure kind into out_dir: per run speed and displacement; panels of the
// attacked runs; ASV bars of `bar_runs` (indices into runs) and fuel bars of the first run
// (reference) plus `bar_runs`.
FigureFiles DrawFigures(const std::vector<RunData>& runs, const std::vector<size_t>& bar_runs,
                        const std::filesystem::path& out_dir);

// One line of the report's table beyond the run's own numbers.
struct ReportCaseInfo {
  std::string attack;   // e.g. "additive g1 = -0.9*s, g2 = -0.9*dv on [50, 80) s"
  std::string stealth;  // verdict of the stealth analysis ("" when not analysed)
};

// report.md: the table of every run (numbers straight from summary.json), the figures, and
// the command and tool version that produced it. Paths in it are relative to report_path.
std::string FormatReport(const std::string& title, const std::vector<RunData>& runs,
                         const std::vector<ReportCaseInfo>& info, const FigureFiles& figures,
                         const std::filesystem::path& report_path, const std::string& command);

// One case of the detection table: its name, stealth verdict (in the set or not) and the
// summary.json of its run with detectors.
struct DetectionCase {
  std::string name;
  std::string stealth;  // "in C", "not in C", "-" (no attack)
  nlohmann::ordered_json summary;
};

// The detection section of report.md: per case, the stealth verdict, the first collision and
// each detector's first alarm ("none" when it never alarmed), from the runs of `experiment`.
std::string FormatDetectionSection(const std::vector<DetectionCase>& cases,
                                   const std::string& experiment);

// One run of the mitigation table (issue 22): the case, the <mitigation> action ("none": the
// same experiment without it) and its summary.json.
struct MitigationCase {
  std::string name;
  std::string action;
  nlohmann::ordered_json summary;
};

// The mitigation section of report.md: per case and action, ASV, mean fuel, fuel per distance,
// collisions, the first switch, the time in fallback and the share of the attack's damage
// recovered, 1 - (M_action - M_baseline) / (M_none - M_baseline) for M = ASV and M = fuel per
// distance (network.fuel_l_per_100km), against the attack-free case "baseline" without
// mitigation ("-" where the attack did no damage).
std::string FormatMitigationSection(const std::vector<MitigationCase>& runs,
                                    const std::string& experiment);

// One run of the safety table (issue 31): the case, the probe ("none": the same experiment
// without its <probe>), the instant the probe brakes [s] (the detector cut-off, also for the run
// without it) and the run's summary.json (with its "safety" block).
struct SafetyCase {
  std::string name;
  std::string probe;
  double brake_at_s = NAN;
  nlohmann::ordered_json summary;
};

// The safety section of report.md: per case, without and with the emergency-brake probe, the
// collisions (the first one), min TTC, TET and max DRAC of the ACC vehicles (summary.json
// "safety"), and each detector's first alarm before the brake ("none": no alarm before it),
// from the runs of `experiment`; `probe` says what the probe does.
std::string FormatSafetySection(const std::vector<SafetyCase>& runs, const std::string& experiment,
                                const std::string& probe);

// One run of the per-law table (issue 23): the law, the experiment that declares it, the case,
// what `check` says of the case's attack under that law, and the run's summary.json.
struct LawCase {
  std::string law;         // controller model and id, "ACC (acc)"
  std::string experiment;  // the experiment file's name
  std::string name;        // the case
  std::string stealth;     // "in C", "not in C", "-" (no attack)
  double attacked_spacing_m = NAN;  // equilibrium spacing under the attack (nominal: none) [m]
  std::string string_stable;         // "yes", "no", "-" (no equilibrium)
  nlohmann::ordered_json summary;
};

// The per-law section of report.md: per law and case, ASV, mean fuel, fuel per distance,
// collisions, the stealth verdict (set C / D) and the equilibrium and string stability that
// `check` finds for the attacked vehicle under that law.
std::string FormatLawSection(const std::vector<LawCase>& runs);

}  // namespace accattack
