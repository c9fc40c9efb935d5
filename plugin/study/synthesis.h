#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/engine_args.h"
#include "io/experiment.h"
#include "study/study.h"
#include "study/synthesis_safety.h"

namespace accattack {

// `acc-attack synthesize` (issue 21): the most damaging attack that named detectors do not
// see. Decision variables are the study's <parameter>s (their ranges are the bounds) used in
// the attack template; <synthesize> (study/synthesis_spec.h) names the damage, the targets
// (detector sets to evade), the training and held-out noise seeds and the budget.
//
// For each target, `starts` searches (NLopt: the constrained global method, then the local
// polish from its best feasible point) maximise the damage averaged over the training seeds on
// the ODE engine (euler: SUMO's update, with the sensor noise), subject to
//   - every attack in C (or D) at every profile time (the stealth check, CheckStealthSet),
//   - no collision on any training seed,
//   - for each evaded detector, max over the training seeds of its statistic from the attack's
//     start on (summary.json's max_statistic_attacked) < threshold x (1 - margin).
// The held-out seeds are never run before the search is over. The best attack of each target
// is then written as an attack file, checked in full, run on the training seeds and validated
// on the held-out seeds (ODE), and confirmed on SUMO on both sets, each reported separately.

// Runs one experiment on an engine and returns its summary.json. `phase` says why: "baseline"
// (attack-free, training seeds), "search", "validate" (ODE: the best attack on the training and
// held-out seeds, the held-out baseline) or "confirm" (SUMO). Tests wrap it to see every run.
using SynthesisRunFunction = std::function<nlohmann::ordered_json(
    const Experiment&, const EngineArgs&, const std::string& phase)>;

// What one attack (a point of the search, or a best attack file) did over a set of seeds.
struct SeedSetResult {
  std::vector<long> seeds;         // the noise seeds (one run with no seed without <noise>)
  std::string error;               // a run failed (the first message)
  std::string undefined;           // the objective is null on a seed: which and why (the first)
  double objective = std::numeric_limits<double>::quiet_NaN();  // mean of the objective's key
  double asv_mps = std::numeric_limits<double>::quiet_NaN();    // means over the seeds
  double fuel_mean_l = std::numeric_limits<double>::quiet_NaN();
  double asv_min = std::numeric_limits<double>::quiet_NaN();
  long collisions = 0;             // over all seeds
  double fraction_in_set_min = std::numeric_limits<double>::quiet_NaN();  // measured, per sample
  // Per detector of the experiment: max over the seeds of the statistic from the attack's
  // start on, and the alarm onsets summed over the seeds (at the target's thresholds).
  std::map<std::string, double> max_statistic;
  std::map<std::string, long> alarms;
  SeedSafety safety;  // min TTC and TET (with the experiment's <safety>; study/synthesis_safety.h)
  // brakeCollision: collisions in the runs with the probe (`collisions`, `max_statistic` and
  // `alarms` are then those of the runs up to the brake).
  long brake_collisions = 0;
};

struct SynthesisOptions {
  std::filesystem::path out_dir;  // DIR
  int jobs = 1;                   // forked searches at a time per rank, >= 1
  bool resume = false;            // continue: searches recorded in DIR/searches.d are skipped
  bool progress = true;
  bool force = false;
  std::string command_line;
};

struct TargetResult {
  SynthesisTarget target;
  // <mitigationActions>: every value is a separate search set of every target, run with that
  // action (index into Study::mitigation_actions); nullopt: the <mitigation> as written.
  std::optional<size_t> action;
  std::string action_name;  // "none", "brake", ... ("" without <mitigationActions>)
  std::string key;          // names searches.d/<key>.<start>.json and targets/<key>/: id or id.action
  double margin = 0.0;
  std::map<std::string, double> thresholds;  // per evaded detector: the threshold used
  std::map<std::string, double> false_alarm_rate;  // its rate on the training baseline
  bool feasible = false;
  std::vector<double> x;           // the best point (the study's searched parameters)
  int best_start = -1;
  long evaluations = 0, feasible_evaluations = 0;
  std::vector<std::string> statuses;  // NLopt's, per start
  double search_objective = std::numeric_limits<double>::quiet_NaN();
  std::filesystem::path attack_file;  // DIR/targets/<id>/best.xml
  std::string check_verdict;          // acc-attack check of that file (full resolution)
  bool check_in_set = false;
  std::string law_scan;               // the attacked law's conditions, in words
  SeedSetResult train_ode, held_out_ode, train_sumo, held_out_sumo;
  // The attack-free runs at its action (fuel increases are against these).
  SeedSetResult baseline_train_ode, baseline_held_out_ode, baseline_train_sumo, baseline_held_out_sumo;
};

struct SynthesisReport {
  std::vector<std::string> parameters;  // the searched ones, in order
  std::vector<TargetResult> targets;
  SeedSetResult baseline_train_ode, baseline_held_out_ode, baseline_train_sumo,
      baseline_held_out_sumo;  // the first target's (at the first <mitigationActions> value)
  long searches = 0, skipped = 0;  // searches in all, and recorded before (--resume)
  int ranks = 1;
  bool root = true;               // false on MPI ranks other than 0 (they report nothing)
  std::string best_target;        // key of the target whose attack is DIR/best.xml ("" when infeasible)
  std::vector<std::string> infeasible;  // keys of the targets no attack met
};

// The whole command: searches (forked, `jobs` at a time; dealt over MPI ranks under mpirun),
// then the best attacks' files, checks, validation and confirmation, and DIR/best.xml,
// frontier.csv, evaluations.csv, frontier.dat and report.md. Throws InvalidInput before any run
// for a study without <synthesize>, without a searched parameter, with a grid (penetration,
// attacked share, seeds, noise seeds of more than one value), or an --out that may not be
// written or holds another study's synthesis.
SynthesisReport Synthesize(const Study& study, const SynthesisOptions& opt,
                           const SynthesisRunFunction& run);

// The default run function: RunExperiment in memory (no folder, no trajectories).
nlohmann::ordered_json RunInMemory(const Experiment& exp, const EngineArgs& engine,
                                   const std::string& phase);

// An attack file with the study's parameters written in as numbers (every identifier equal to a
// parameter name in an attribute value becomes "(value)"), runnable without the study.
std::string InstantiateAttackFile(const std::filesystem::path& template_file,
                                  const std::map<std::string, double>& constants,
                                  const std::string& comment);

// The gnuplot body of the frontier figure over DIR/frontier.dat (report/figures.h renders it).
std::string FrontierPlot(const SynthesisReport& report, const std::filesystem::path& dat);

}  // namespace accattack
