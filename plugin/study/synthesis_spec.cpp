#include "study/synthesis_spec.h"

#include <algorithm>
#include <limits>
#include <set>

#include "io/experiment.h"
#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

namespace {

constexpr long kMaxSeeds = 100000;

// <trainingSeeds|heldOutSeeds values="1 2 3"/> or from="1" count="n": noise seeds (any 64-bit
// integer, as <noiseSeeds>).
std::vector<long> ReadSeedList(const XmlFile& xml, pugi::xml_node node) {
  ElementReader r(xml, node, {"values", "from", "count"});
  RejectUnknownChildren(xml, node, {});
  if (r.Has("values") == r.Has("from")) r.Fail("needs either values=\"1 2 3\" or from=\"1\" count=\"n\"");
  std::vector<long> out;
  if (r.Has("values")) {
    for (const auto& w : r.IdList("values")) {
      size_t used = 0;
      long x = 0;
      try {
        x = std::stol(w, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != w.size()) r.Fail("values: '" + w + "' is not an integer");
      out.push_back(x);
    }
  } else {
    const long from = r.Integer("from", 0, std::numeric_limits<long>::min(), std::numeric_limits<long>::max());
    const long count = r.Integer("count", 0, 1, kMaxSeeds);
    if (from > std::numeric_limits<long>::max() - (count - 1)) r.Fail("the last seed overflows a 64-bit integer");
    for (long i = 0; i < count; ++i) out.push_back(from + i);
  }
  if (out.size() > static_cast<size_t>(kMaxSeeds)) r.Fail("more than 100000 seeds");
  std::set<long> unique(out.begin(), out.end());
  if (unique.size() != out.size()) r.Fail("a seed is listed twice");
  return out;
}

SynthesisTarget ReadTarget(const XmlFile& xml, pugi::xml_node node) {
  ElementReader r(xml, node, {"id", "evade", "falseAlarmRate", "margin", "best"});
  RejectUnknownChildren(xml, node, {});
  SynthesisTarget t;
  t.where = r.Where();
  t.id = r.String("id");
  if (t.id.empty() || t.id.find_first_of(" \t\r\n/\\,\"'.") != std::string::npos) {
    r.Fail("id=\"" + t.id + "\": expected a non-empty name without blanks, dots, commas, quotes or slashes");
  }
  if (r.Has("evade")) t.evade = SplitIds(r.String("evade"));
  if (r.Has("falseAlarmRate")) {
    t.false_alarm_rate = r.Double("falseAlarmRate", ValueRange{0.0, 1.0, false, true, ""});
    if (t.evade.empty()) r.Fail("falseAlarmRate needs detectors to evade");
  }
  if (r.Has("margin")) t.margin = r.Double("margin", ValueRange{0.0, 1.0, false, true, ""});
  if (r.Has("best")) {
    const std::string b = r.String("best");
    if (b != "true" && b != "false") r.Fail("best=\"" + b + "\": expected true or false");
    t.best = b == "true";
  }
  return t;
}

}  // namespace

std::string SynthesisSpec::ObjectiveKey() const {
  if (objective == "asv") return "asv_mps";
  if (objective == "fuel") return "fuel_mean_l";
  if (objective == "throughput") return "network.throughput_vph";
  if (objective == "ttc" || objective == "brakeCollision") return "safety.network.min_ttc_s";
  if (objective == "tet") return "safety.network.tet_s";
  return "network.mean_time_loss_s";
}

const SynthesisTarget& SynthesisSpec::BestTarget() const {
  for (const auto& t : targets) {
    if (t.best) return t;
  }
  return targets.back();
}

SynthesisSpec ReadSynthesisSpec(const XmlFile& xml, pugi::xml_node node) {
  ElementReader r(xml, node,
                  {"objective", "margin", "globalEvals", "localEvals", "starts", "global", "local",
                   "seed", "population", "confirm", "checkSamples", "checkProfileSamples", "ttcCap"});
  RejectUnknownChildren(xml, node, {"trainingSeeds", "heldOutSeeds", "target"});
  SynthesisSpec s;
  s.where = r.Where();
  if (r.Has("objective")) s.objective = r.String("objective");
  if (s.objective != "asv" && s.objective != "fuel" && s.objective != "throughput" &&
      s.objective != "timeLoss" && s.objective != "ttc" && s.objective != "tet" && s.objective != "brakeCollision") {
    r.Fail("objective=\"" + s.objective + "\": expected asv, fuel, throughput, timeLoss, ttc, tet or brakeCollision");
  }
  if (r.Has("ttcCap") && s.objective != "ttc" && !s.UnderBrake()) {
    r.Fail("ttcCap applies to objective=\"ttc\" or \"brakeCollision\" only");
  }
  s.ttc_cap = r.Double("ttcCap", 60.0, ValueRange{0.0, 1e6, true, false, "s"});
  s.margin = r.Double("margin", 0.1, ValueRange{0.0, 1.0, false, true, ""});
  s.global_evaluations = static_cast<int>(r.Integer("globalEvals", 200, 1, 1000000));
  s.local_evaluations = static_cast<int>(r.Integer("localEvals", 60, 0, 1000000));
  s.starts = static_cast<int>(r.Integer("starts", 1, 1, 1000));
  if (r.Has("global")) s.global = r.String("global");
  if (r.Has("local")) s.local = r.String("local");
  if (s.global.rfind("GN_", 0) != 0) r.Fail("global=\"" + s.global + "\": expected a derivative-free global NLopt method (GN_...)");
  if (s.local.rfind("LN_", 0) != 0) r.Fail("local=\"" + s.local + "\": expected a derivative-free local NLopt method (LN_...)");
  if (s.starts > 1 && s.global.rfind("GN_DIRECT", 0) == 0) {
    r.Fail("starts=" + std::to_string(s.starts) + " with " + s.global +
           ", which is deterministic: every start would repeat the same search (use GN_ISRES or GN_CRS2_LM)");
  }
  s.seed = r.Integer("seed", 1, 0, 4294967295L - 1000);
  s.population = static_cast<int>(r.Integer("population", 0, 0, 10000));
  if (r.Has("confirm")) {
    const std::string c = r.String("confirm");
    if (c != "sumo" && c != "none") r.Fail("confirm=\"" + c + "\": expected sumo or none");
    s.confirm_sumo = c == "sumo";
  }
  s.check_samples = r.Integer("checkSamples", 501, 3, 100000);
  s.check_profile_samples = r.Integer("checkProfileSamples", 11, 2, 10000);
  if (auto n = node.child("trainingSeeds")) {
    if (n.next_sibling("trainingSeeds")) throw InvalidInput(xml.Where(n.next_sibling("trainingSeeds")) + ": second <trainingSeeds>");
    s.training_seeds = ReadSeedList(xml, n);
  }
  if (auto n = node.child("heldOutSeeds")) {
    if (n.next_sibling("heldOutSeeds")) throw InvalidInput(xml.Where(n.next_sibling("heldOutSeeds")) + ": second <heldOutSeeds>");
    s.held_out_seeds = ReadSeedList(xml, n);
    for (long h : s.held_out_seeds) {
      if (std::find(s.training_seeds.begin(), s.training_seeds.end(), h) != s.training_seeds.end()) {
        throw InvalidInput(xml.Where(n) + ": <heldOutSeeds> noise seed " + std::to_string(h) +
                           " is also a training seed: held-out seeds are never seen by the search");
      }
    }
    if (s.training_seeds.empty()) throw InvalidInput(xml.Where(n) + ": <heldOutSeeds> needs <trainingSeeds>");
  }
  std::set<std::string> ids;
  int best = 0;
  for (pugi::xml_node t : node.children("target")) {
    s.targets.push_back(ReadTarget(xml, t));
    if (!ids.insert(s.targets.back().id).second) {
      throw InvalidInput(s.targets.back().where + ": duplicate target id '" + s.targets.back().id + "'");
    }
    best += s.targets.back().best;
  }
  if (s.targets.empty()) r.Fail("needs at least one <target id=\"...\" evade=\"...\"/> (evade=\"\" for none)");
  if (best > 1) r.Fail("more than one target has best=\"true\"");
  return s;
}

void CheckSynthesisAgainst(SynthesisSpec& spec, const Experiment& exp) {
  if (spec.SafetyObjective() && !exp.safety) {
    throw InvalidInput(spec.where + ": objective=\"" + spec.objective + "\" (" + spec.ObjectiveKey() +
                       ") needs safety measures, but the experiment " + exp.file.string() +
                       " has no <safety ttc drac pet range/> element: add one (docs/metrics.md#safety-measures) "
                       "or choose an objective the scenario produces (asv, fuel)");
  }
  if (spec.UnderBrake() && exp.probes.empty()) {
    throw InvalidInput(spec.where + ": objective=\"brakeCollision\" needs an emergency brake, but the experiment " +
                       exp.file.string() + " has no <probe vehicles at decel/> element (docs/experiments.md#probe)");
  }
  if (!spec.training_seeds.empty() && !exp.noise.enabled()) {
    throw InvalidInput(spec.where + ": <trainingSeeds> set the <noise> seed, but the experiment " +
                       exp.file.string() + " has no <noise> with a standard deviation > 0");
  }
  for (auto& t : spec.targets) {
    if (t.evade.size() == 1 && t.evade.front() == "all") {
      t.evade.clear();
      for (const auto& d : exp.detectors) t.evade.push_back(d.id);
      if (t.evade.empty()) throw InvalidInput(t.where + ": evade=\"all\", but the experiment has no <detector>");
    }
    std::set<std::string> seen;
    for (const auto& id : t.evade) {
      if (!seen.insert(id).second) throw InvalidInput(t.where + ": evade lists '" + id + "' twice");
      const bool known = std::any_of(exp.detectors.begin(), exp.detectors.end(),
                                     [&](const DetectorSpec& d) { return d.id == id; });
      if (!known) {
        std::string list;
        for (const auto& d : exp.detectors) list += (list.empty() ? "" : ", ") + d.id;
        throw InvalidInput(t.where + ": evade names detector '" + id + "', which the experiment " +
                           exp.file.string() + " does not declare (it has: " +
                           (list.empty() ? std::string("none") : list) + ")");
      }
    }
    if (t.false_alarm_rate && spec.training_seeds.empty()) {
      throw InvalidInput(t.where + ": falseAlarmRate needs <trainingSeeds> (the attack-free runs it is measured on)");
    }
  }
}

}  // namespace accattack
