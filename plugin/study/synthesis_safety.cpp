#include "study/synthesis_safety.h"

#include <cmath>

#include "study/synthesis_spec.h"
#include <algorithm>

#include "util/error.h"

namespace accattack {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// summary.json's safety.network, or nullptr.
const Json* SafetyNetwork(const Json& summary) {
  if (!summary.contains("safety") || !summary["safety"].is_object()) return nullptr;
  const Json& s = summary["safety"];
  return s.contains("network") && s["network"].is_object() ? &s["network"] : nullptr;
}

std::string Cell(double x) { return std::isfinite(x) ? FormatNumber(x) : std::string(); }

}  // namespace

double CappedMinTtc(const Json& summary, double cap) {
  const Json* n = SafetyNetwork(summary);
  if (!n) return kNaN;
  const Json& ttc = n->contains("min_ttc_s") ? (*n)["min_ttc_s"] : Json(nullptr);
  if (!ttc.is_number()) return cap;  // never closing: TTC undefined at every sample
  return std::min(ttc.get<double>(), cap);
}

double TetOfRun(const Json& summary) {
  const Json* n = SafetyNetwork(summary);
  if (!n || !n->contains("tet_s") || !(*n)["tet_s"].is_number()) return kNaN;
  return (*n)["tet_s"].get<double>();
}

double BrakeTime(const Experiment& exp) {
  double at = exp.end;
  for (const auto& p : exp.probes) at = std::min(at, p.at_s);
  return at;
}

UntilBrake::UntilBrake(Experiment& exp) : exp_(exp), probes_(exp.probes), end_(exp.end), metrics_(exp.metrics) {
  const double at = BrakeTime(exp);
  exp.probes.clear();
  exp.end = std::max(at, exp.step_length);
  if (exp.metrics) {  // the ASV window within the shortened run (its ASV is not used)
    exp.metrics->asv_end = std::min(exp.metrics->asv_end, exp.end);
    if (exp.metrics->asv_begin >= exp.metrics->asv_end) exp.metrics->asv_begin = 0.0;
  }
}

UntilBrake::~UntilBrake() {
  exp_.probes = probes_;
  exp_.end = end_;
  exp_.metrics = metrics_;
}

double ObjectiveOfRun(const SynthesisSpec& spec, const Json& summary, const Json& metrics) {
  if (spec.UnderBrake()) {  // a collision is TTC 0 (contact), the smallest value there is
    const bool collided = summary.contains("collisions") && summary["collisions"].is_array() &&
                          !summary["collisions"].empty() && SafetyNetwork(summary);
    return collided ? 0.0 : CappedMinTtc(summary, spec.ttc_cap);
  }
  if (spec.objective == "ttc") return CappedMinTtc(summary, spec.ttc_cap);
  if (spec.objective == "tet") return TetOfRun(summary);
  const std::string key = spec.ObjectiveKey();
  return metrics.contains(key) && metrics[key].is_number() ? metrics[key].get<double>() : kNaN;
}

void SeedSafety::Add(const Json& summary, double cap) {
  const double ttc = CappedMinTtc(summary, cap);
  if (!std::isfinite(ttc)) return;
  const Json& raw = (*SafetyNetwork(summary))["min_ttc_s"];
  never_closing += !raw.is_number();
  ++runs;
  ttc_sum += ttc;
  tet_sum += TetOfRun(summary);
  if (!(ttc >= min_ttc_worst_s)) min_ttc_worst_s = ttc;
  min_ttc_s = ttc_sum / static_cast<double>(runs);
  tet_s = tet_sum / static_cast<double>(runs);
}

std::string SafetyColumnsHeader() {
  return ",min_ttc_s,min_ttc_worst_s,never_closing_runs,tet_s,heldout_min_ttc_s,heldout_tet_s,sumo_min_ttc_s,"
         "sumo_tet_s,sumo_heldout_min_ttc_s,sumo_heldout_tet_s,baseline_min_ttc_s,baseline_tet_s";
}

std::string SafetyCells(bool feasible, const SeedSafety& train, const SeedSafety& held_out, const SeedSafety& sumo,
                        const SeedSafety& sumo_held_out, const SeedSafety& baseline) {
  if (!feasible) return std::string(12, ',');
  return "," + Cell(train.min_ttc_s) + "," + Cell(train.min_ttc_worst_s) + "," +
         (train.runs > 0 ? std::to_string(train.never_closing) : std::string()) + "," + Cell(train.tet_s) + "," +
         Cell(held_out.min_ttc_s) + "," + Cell(held_out.tet_s) + "," + Cell(sumo.min_ttc_s) + "," +
         Cell(sumo.tet_s) + "," + Cell(sumo_held_out.min_ttc_s) + "," + Cell(sumo_held_out.tet_s) + "," +
         Cell(baseline.min_ttc_s) + "," + Cell(baseline.tet_s);
}

}  // namespace accattack
