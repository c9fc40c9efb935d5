#pragma once

#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "io/experiment.h"

namespace accattack {

struct SynthesisSpec;

// brakeCollision: the brake time (the earliest <probe at>).
double BrakeTime(const Experiment& exp);

// While it lives, `exp` is the experiment up to the brake: no probe, the run ending at the brake
// (its detectors, collisions and stealth are those of the run with the probe before the brake:
// the probe changes nothing earlier); restored at the end of its scope.
class UntilBrake {
 public:
  explicit UntilBrake(Experiment& exp);
  ~UntilBrake();
  UntilBrake(const UntilBrake&) = delete;
  UntilBrake& operator=(const UntilBrake&) = delete;

 private:
  Experiment& exp_;
  std::vector<ProbeSpec> probes_;
  double end_;
  std::optional<MetricsSpec> metrics_;
};

// The safety measures of `acc-attack synthesize` (issue 31, docs/synthesis.md "Safety
// objectives"): what the searches minimise or maximise with objective="ttc" / "tet", and what
// frontier.csv and report.md show for every result of an experiment with <safety>.
//
// A run's min TTC is summary.json's safety.network.min_ttc_s (the smallest true TTC of any ACC
// vehicle, attacked or not) capped at <synthesize ttcCap>: min(min TTC, cap), and the cap when no
// ACC vehicle ever closed on a leader within range (the key is null: TTC undefined at every
// sample). A run's TET is safety.network.tet_s (summed over the ACC vehicles).

// The capped min TTC of one run; NaN when the summary has no "safety" block.
double CappedMinTtc(const nlohmann::ordered_json& summary, double cap);
// safety.network.tet_s of one run; NaN when the summary has no "safety" block.
double TetOfRun(const nlohmann::ordered_json& summary);

// The objective's value of one run: the capped min TTC (ttc; brakeCollision: 0 when the run has a
// collision, the run being the one with the probe), the TET (tet), else the number at
// the objective's key in the run's metrics (sweep's MetricsOfSummary); NaN when undefined.
double ObjectiveOfRun(const SynthesisSpec& spec, const nlohmann::ordered_json& summary,
                      const nlohmann::ordered_json& metrics);

// The safety measures over a set of seeds (one run per seed).
struct SeedSafety {
  long runs = 0;           // runs whose summary had a "safety" block
  long never_closing = 0;  // of them, runs whose min TTC was undefined (counted as the cap)
  double min_ttc_s = std::numeric_limits<double>::quiet_NaN();        // mean of the capped min TTC
  double min_ttc_worst_s = std::numeric_limits<double>::quiet_NaN();  // smallest capped min TTC
  double tet_s = std::numeric_limits<double>::quiet_NaN();            // mean TET
  double ttc_sum = 0.0, tet_sum = 0.0;

  // Folds one run's summary in (nothing without a "safety" block).
  void Add(const nlohmann::ordered_json& summary, double cap);
};

// frontier.csv's safety columns (appended to every row when the experiment has <safety>): the
// header (",min_ttc_s,...") and one row's cells (all empty for an infeasible target).
std::string SafetyColumnsHeader();
std::string SafetyCells(bool feasible, const SeedSafety& train, const SeedSafety& held_out,
                        const SeedSafety& sumo, const SeedSafety& sumo_held_out,
                        const SeedSafety& baseline);

}  // namespace accattack
