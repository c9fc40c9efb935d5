#include <cmath>
#include <string>
#include <unordered_map>

#include "session/summary.h"

namespace accattack {

namespace {
using Json = nlohmann::ordered_json;

Json Value(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
// Times are t0 + k dt in floating point: reported to 1e-9 s.
Json Time(double t) { return std::isfinite(t) ? Json(std::round(t * 1e9) / 1e9) : Json(nullptr); }

// The smaller of two minima where NaN means none (and the larger for maxima).
double MinOf(double a, double b) { return std::isnan(a) || b < a ? b : a; }
double MaxOf(double a, double b) { return std::isnan(a) || b > a ? b : a; }

// Conflicts per ego vehicle, counted once (a lookup per ACC vehicle: linear in the file, not
// vehicles x conflicts, at thousands of vehicles).
std::unordered_map<std::string, long> ConflictsByEgo(const std::vector<SsmConflict>& conflicts) {
  std::unordered_map<std::string, long> n;
  for (const auto& c : conflicts) ++n[c.ego];
  return n;
}

void Extreme(const std::optional<SsmExtreme>& e, const char* value_key, const char* time_key,
             Json& into) {
  into[value_key] = e ? Value(e->value) : Json(nullptr);
  into[time_key] = e ? Time(e->time) : Json(nullptr);
}

Json SsmJson(const RunInfo& info) {
  if (!info.ssm_conflicts) return nullptr;
  Json conflicts = Json::array();
  for (const auto& c : *info.ssm_conflicts) {
    Json j = {{"ego", c.ego}, {"foe", c.foe}, {"begin_s", Time(c.begin)}, {"end_s", Time(c.end)}};
    Extreme(c.min_ttc, "min_ttc_s", "min_ttc_time_s", j);
    j["min_ttc_type"] = c.min_ttc ? Json(c.min_ttc->type) : Json(nullptr);
    Extreme(c.max_drac, "max_drac_mps2", "max_drac_time_s", j);
    Extreme(c.pet, "pet_s", "pet_time_s", j);
    conflicts.push_back(std::move(j));
  }
  return {{"file", info.ssm_file.empty() ? Json(nullptr) : Json(info.ssm_file)},
          {"conflicts", conflicts}};
}
}  // namespace

nlohmann::ordered_json SafetySummary(const SafetyThresholds& th, const RunRecorder& rec,
                                     const RunInfo& info) {
  Json vehicles = Json::object();
  long acc = 0, below = 0;
  long acc_conflicts = 0;
  double min_ttc = NAN, min_perceived = NAN, max_drac = NAN, tet = 0.0, tit = 0.0;
  const auto by_ego = info.ssm_conflicts ? ConflictsByEgo(*info.ssm_conflicts)
                                         : std::unordered_map<std::string, long>{};
  for (const auto& [id, r] : rec.vehicles()) {
    if (!r.acc || !r.acc->safety) continue;
    const SafetyTally& s = *r.acc->safety;
    ++acc;
    below += s.samples_below_ttc > 0;
    min_ttc = MinOf(min_ttc, s.min_ttc_s);
    min_perceived = MinOf(min_perceived, s.min_perceived_ttc_s);
    max_drac = MaxOf(max_drac, s.max_drac_mps2);
    tet += s.tet_s;
    tit += s.tit_s2;
    Json v = {{"min_ttc_s", Value(s.min_ttc_s)},
              {"min_ttc_time_s", Time(s.min_ttc_time_s)},
              {"min_perceived_ttc_s", Value(s.min_perceived_ttc_s)},
              {"min_perceived_ttc_time_s", Time(s.min_perceived_ttc_time_s)},
              {"tet_s", s.tet_s},
              {"perceived_tet_s", s.perceived_tet_s},
              {"tit_s2", s.tit_s2},
              {"max_drac_mps2", Value(s.max_drac_mps2)},
              {"max_drac_time_s", Time(s.max_drac_time_s)}};
    if (info.ssm_conflicts) {
      const auto it = by_ego.find(id);
      const long n = it == by_ego.end() ? 0 : it->second;
      v["ssm_conflicts"] = n;
      acc_conflicts += n;
    }
    vehicles[id] = std::move(v);
  }
  Json network = {{"acc_vehicles", acc},
                  {"vehicles_below_ttc", below},
                  {"min_ttc_s", Value(min_ttc)},
                  {"min_perceived_ttc_s", Value(min_perceived)},
                  {"tet_s", tet},
                  {"tit_s2", tit},
                  {"max_drac_mps2", Value(max_drac)},
                  {"ssm_conflicts", info.ssm_conflicts ? Json(acc_conflicts) : Json(nullptr)}};
  return {{"thresholds",
           {{"ttc_s", th.ttc_s}, {"drac_mps2", th.drac_mps2}, {"pet_s", th.pet_s},
            {"range_m", th.range_m}}},
          {"vehicles", vehicles},
          {"network", network},
          {"ssm", SsmJson(info)}};
}

}  // namespace accattack
