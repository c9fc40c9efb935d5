#include "detect/detection.h"

#include <cmath>

#include "util/seeded_hash.h"

namespace accattack {

namespace {
nlohmann::ordered_json NumOrNull(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}
// Times are t0 + k dt in floating point (50.300000000000004): reported to 1e-9 s.
double RoundTime(double t) { return std::round(t * 1e9) / 1e9; }
void Max(double& m, double x) {
  if (std::isfinite(x) && !(m >= x)) m = x;
}
nlohmann::ordered_json ChecksJson(const CheckFailures& n) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (size_t c = 0; c < kPlausibilityChecks; ++c) j[ToString(static_cast<PlausibilityCheck>(c))] = n[c];
  return j;
}
}  // namespace

DetectionMonitor::DetectionMonitor(std::vector<DetectorSpec> specs, long noise_seed)
    : specs_(std::move(specs)), noise_seed_(noise_seed), tallies_(specs_.size()) {}

DetectorBank DetectionMonitor::NewBank(const std::string& vehicle, V2vChannel* channel,
                                       int receiver) const {
  DetectorBank pv;
  for (const DetectorSpec& d : specs_) {
    pv.detectors.push_back(d.Make());
    // Observer link noise: seeded by the <noise> seed and the detector's own seed.
    const ObserverLinkParams* reads = d.BeaconLink();
    const long own_seed = reads != nullptr ? reads->seed : 0;
    const std::uint64_t seed = static_cast<std::uint64_t>(noise_seed_) * 0x9e3779b97f4a7c15ull ^
                               static_cast<std::uint64_t>(own_seed + 1);
    pv.keys.push_back(NoiseKey(seed, vehicle));
    int link = -1;
    if (channel != nullptr && reads != nullptr) {
      link = channel->law_link(receiver);
      if (link < 0) link = channel->AddLink(receiver, reads->ObserverLink(pv.keys.back()));
    }
    pv.link.push_back(link);
  }
  pv.alarm.assign(specs_.size(), 0);
  pv.alarmed_ever.assign(specs_.size(), 0);
  return pv;
}

const std::vector<std::uint8_t>& DetectionMonitor::Update(const std::string& vehicle,
                                                           DetectorInput in) {
  auto it = by_id_.find(vehicle);
  if (it == by_id_.end()) it = by_id_.emplace(vehicle, NewBank(vehicle)).first;
  return Update(it->second, in);
}

const std::vector<std::uint8_t>& DetectionMonitor::Update(
    DetectorBank& pv, DetectorInput in, const std::vector<ReceivedBeacons>* received) {
  if (in.attack_active) {
    pv.attack_started = true;
    if (!(first_attack_s_ <= in.t)) first_attack_s_ = in.t;
  }
  for (size_t j = 0; j < specs_.size(); ++j) {
    const int link = pv.link[j];
    in.beacons = nullptr;
    if (received != nullptr && link >= 0) in.beacons = &(*received)[static_cast<size_t>(link)];
    const double stat = pv.detectors[j]->Update(in);
    Tally& tally = tallies_[j];
    if (const CheckFailures* failed = pv.detectors[j]->FailedChecks()) {
      CheckFailures& sum = in.attack_active ? tally.checks_attacked : tally.checks_attack_free;
      for (size_t c = 0; c < kPlausibilityChecks; ++c) sum[c] += (*failed)[c];
    }
    Max(pv.attack_started ? tally.max_statistic_attacked : tally.max_statistic, stat);
    const std::uint8_t on = stat > specs_[j].threshold ? 1 : 0;
    if (on && !pv.alarm[j]) {  // an onset
      ++tally.alarms;
      if (!in.attack_active) ++tally.false_alarms;
      if (!pv.alarmed_ever[j]) {
        pv.alarmed_ever[j] = 1;
        ++tally.vehicles_alarmed;
      }
      if (!(tally.first_alarm_s <= in.t)) tally.first_alarm_s = in.t;
      if (std::isfinite(first_attack_s_) && in.t >= first_attack_s_ &&
          !(tally.first_alarm_after_attack_s <= in.t)) {
        tally.first_alarm_after_attack_s = in.t;
      }
    }
    pv.alarm[j] = on;
  }
  return pv.alarm;
}

nlohmann::ordered_json DetectionMonitor::ToJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (size_t i = 0; i < specs_.size(); ++i) {
    const Tally& t = tallies_[i];
    nlohmann::ordered_json d;
    d["type"] = ToString(specs_[i].type);
    d["threshold"] = specs_[i].threshold;
    d["alarms"] = t.alarms;
    d["first_alarm_s"] = NumOrNull(RoundTime(t.first_alarm_s));
    d["delay_s"] = std::isfinite(t.first_alarm_after_attack_s)
                       ? nlohmann::ordered_json(RoundTime(t.first_alarm_after_attack_s - first_attack_s_))
                       : nlohmann::ordered_json(nullptr);
    d["false_alarms"] = t.false_alarms;
    d["vehicles_alarmed"] = t.vehicles_alarmed;
    d["max_statistic"] = NumOrNull(t.max_statistic);
    d["max_statistic_attacked"] = NumOrNull(t.max_statistic_attacked);
    if (specs_[i].type == DetectorType::kPlausibility) {
      d["checks_failed"] = ChecksJson(t.checks_attack_free);
      d["checks_failed_attacked"] = ChecksJson(t.checks_attacked);
    }
    j[specs_[i].id] = std::move(d);
  }
  return j;
}

}  // namespace accattack
