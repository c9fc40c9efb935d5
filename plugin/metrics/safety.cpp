#include "metrics/safety.h"

#include "util/error.h"

namespace accattack {

void SafetyThresholds::Validate() const {
  const std::string what = where.empty() ? "<safety>" : where + ": <safety>";
  RequireIn(what, "ttc", ttc_s, kSafetyTtcRange);
  RequireIn(what, "drac", drac_mps2, kSafetyDracRange);
  RequireIn(what, "pet", pet_s, kSafetyPetRange);
  RequireIn(what, "range", range_m, kSafetyRangeRange);
}

namespace {
bool LeaderInRange(const Observation& o, double range_m) {
  return o.has_leader && std::isfinite(o.s) && std::isfinite(o.dv) && o.s <= range_m;
}
}  // namespace

double TimeToCollision(const Observation& o, double range_m) {
  if (!LeaderInRange(o, range_m)) return NAN;
  if (o.s <= 0.0) return 0.0;
  if (!(o.dv < 0.0)) return NAN;
  return o.s / -o.dv;
}

double DecelerationToAvoidCrash(const Observation& o, double range_m) {
  if (!LeaderInRange(o, range_m) || o.s <= 0.0) return NAN;
  if (!(o.dv < 0.0)) return 0.0;
  return 0.5 * o.dv * o.dv / o.s;
}

void SafetyTally::Add(double t, const Observation& truth, const Observation* perceived,
                      const SafetyThresholds& th) {
  const double dt = samples > 0 ? t - last_t : 0.0;
  last_t = t;
  ++samples;
  const double ttc = TimeToCollision(truth, th.range_m);
  if (!std::isnan(ttc)) {
    if (!(ttc >= min_ttc_s)) {  // NaN min: the first
      min_ttc_s = ttc;
      min_ttc_time_s = t;
    }
    if (ttc < th.ttc_s) {
      ++samples_below_ttc;
      tet_s += dt;
      tit_s2 += dt * (th.ttc_s - ttc);
    }
  }
  const double drac = DecelerationToAvoidCrash(truth, th.range_m);
  if (!std::isnan(drac) && !(drac <= max_drac_mps2)) {
    max_drac_mps2 = drac;
    max_drac_time_s = t;
  }
  if (perceived == nullptr) return;
  const double pttc = TimeToCollision(*perceived, th.range_m);
  if (std::isnan(pttc)) return;
  if (!(pttc >= min_perceived_ttc_s)) {
    min_perceived_ttc_s = pttc;
    min_perceived_ttc_time_s = t;
  }
  if (pttc < th.ttc_s) perceived_tet_s += dt;
}

}  // namespace accattack
