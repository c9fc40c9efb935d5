#pragma once

#include <optional>
#include <pugixml.hpp>
#include <string>
#include <vector>

namespace accattack {

class XmlFile;
struct Experiment;

// One detector set an attack must evade (<target> of <synthesize>): the search maximises the
// damage subject to every named detector's statistic staying below its threshold x (1 - margin)
// on every training noise seed.
struct SynthesisTarget {
  std::string id;                  // names the row of frontier.csv and targets/<id>/
  std::vector<std::string> evade;  // detector ids of the experiment (evade="all": every one)
  // The threshold of each evaded detector is the one with this false-alarm rate [-] on the
  // attack-free runs of the training seeds (in [0, 1)); absent: the experiment's threshold.
  std::optional<double> false_alarm_rate;
  std::optional<double> margin;  // [-], in [0, 1); absent: <synthesize margin>
  bool best = false;             // its attack is DIR/best.xml (default: the last target)
  std::string where;             // file:line
};

// <synthesize ...> of a study file: `acc-attack synthesize` (issue 21).
struct SynthesisSpec {
  // The damage maximised: asv (asv_mps), fuel (fuel_mean_l: the mean fuel of the ASV vehicles),
  // throughput (network.throughput_vph, minimised), timeLoss (network.mean_time_loss_s), or with
  // the experiment's <safety>: ttc (safety.network.min_ttc_s capped at ttc_cap, minimised) or tet
  // (safety.network.tet_s), or with <safety> and a <probe>: brakeCollision (the capped min TTC of
  // the run with the probe, 0 with a collision, minimised; detectors and collisions are
  // constrained on the run up to the brake).
  std::string objective = "asv";
  // ttcCap [s], in (0, 1e6]: a run's min TTC counts as min(min TTC, cap), and as the cap when
  // the ACC vehicles never close on a leader within range (TTC undefined at every sample).
  double ttc_cap = 60.0;
  double margin = 0.1;                 // [-], in [0, 1): statistic < threshold (1 - margin)
  int global_evaluations = 200;        // globalEvals, in [1, 10^6], per start
  int local_evaluations = 60;          // localEvals, in [0, 10^6], per start
  int starts = 1;                      // in [1, 1000]: independent searches per target
  std::string global = "GN_ISRES";     // NLopt global method (constrained: GN_ISRES; others penalised)
  std::string local = "LN_COBYLA";     // NLopt local polish (violation <= 0 as a constraint)
  long seed = 1;                       // NLopt's random seed of start 0 (start k: seed + k)
  int population = 0;                  // of the stochastic global method, in [0, 10^4]; 0: NLopt's
  bool confirm_sumo = true;            // confirm="sumo" (default) | "none"
  // The stealth check during the search: samples per function and profile times (the final
  // check of each best attack uses acc-attack check's defaults).
  long check_samples = 501;            // checkSamples, in [3, 10^5]
  long check_profile_samples = 11;     // checkProfileSamples, in [2, 10^4]
  std::vector<long> training_seeds;    // <trainingSeeds>: noise seeds the search sees
  std::vector<long> held_out_seeds;    // <heldOutSeeds>: never seen by the search
  std::vector<SynthesisTarget> targets;
  std::string where;                   // file:line of <synthesize>

  // The summary.json key of the objective and whether larger is more damage.
  std::string ObjectiveKey() const;
  bool Maximise() const { return objective != "throughput" && objective != "ttc" && objective != "brakeCollision"; }
  // The objective is a safety measure of summary.json's "safety" block (needs <safety>).
  bool SafetyObjective() const { return objective == "ttc" || objective == "tet" || UnderBrake(); }
  // brakeCollision: every seed is run twice, up to the brake (constraints) and with it (damage).
  bool UnderBrake() const { return objective == "brakeCollision"; }
  const SynthesisTarget& BestTarget() const;
};

// Reads <synthesize> (strictly: unknown attributes and children, values outside their ranges,
// overlapping training and held-out seeds, duplicate target ids are InvalidInput with
// file:line).
SynthesisSpec ReadSynthesisSpec(const XmlFile& xml, pugi::xml_node node);

// Checks the spec against the study's experiment: every evaded detector exists (evade="all"
// is expanded), noise seeds need a <noise>. Throws InvalidInput with the target's file:line.
void CheckSynthesisAgainst(SynthesisSpec& spec, const Experiment& exp);

}  // namespace accattack
