#include "cli/reproduce_platoon_measure.h"

#include <algorithm>

#include "model/acc_controller.h"

namespace accattack::cli {

namespace {

// max_i x_i / x_{i−1} for i ≥ from (NaN if no such pair).
double MaxRatio(const std::vector<double>& x, size_t from) {
  double best = NAN;
  for (size_t i = std::max<size_t>(from, 1); i < x.size(); ++i) {
    const double r = x[i] / x[i - 1];
    if (std::isnan(best) || r > best) best = r;
  }
  return best;
}

}  // namespace

double PlatoonMeasures::SpeedGain() const { return MaxRatio(speed_amp, 1); }

double PlatoonMeasures::StringSpeedGain() const {
  return speed_amp.size() < 2 ? NAN : speed_amp.back() / speed_amp.front();
}

double PlatoonMeasures::SpacingGain() const { return MaxRatio(spacing_amp, 2); }

void PlatoonCollector::Add(const TrajectoryRow& row) {
  auto it = tracks_.find(row.vehicle);
  if (it == tracks_.end()) it = tracks_.emplace(std::string(row.vehicle), Track{}).first;
  Track& tr = it->second;
  tr.last_pos = row.pos;
  const bool follower = row.controller != nullptr;
  tr.follower = tr.follower || follower;
  if (follower && row.truth.has_leader) min_spacing_ = std::min(min_spacing_, row.truth.s);
  if (row.t < begin_ - 1e-9 || row.t >= end_ - 1e-9) return;
  tr.speed_amp = std::max(tr.speed_amp, std::abs(row.speed - v_ref_));
  tr.v_min = std::min(tr.v_min, row.speed);
  tr.v_max = std::max(tr.v_max, row.speed);
  if (follower && row.truth.has_leader) {
    const double s_eq = row.controller->law().EquilibriumSpacing(row.speed);
    tr.spacing_amp = std::max(tr.spacing_amp, std::abs(row.truth.s - s_eq));
  }
}

PlatoonMeasures PlatoonCollector::Finish() const {
  // The string's order: vehicles not driven by a controller (the leader) first, then the
  // followers by position. (An in-memory run does not read the position of a vehicle it
  // does not drive: the leader's rows say 0.)
  std::vector<std::tuple<bool, double, std::string>> order;
  for (const auto& [id, tr] : tracks_) order.emplace_back(tr.follower, -tr.last_pos, id);
  std::sort(order.begin(), order.end());
  PlatoonMeasures m;
  m.min_spacing = min_spacing_;
  for (const auto& [follower, neg_pos, id] : order) {
    const Track& tr = tracks_.find(id)->second;
    m.vehicles.push_back(id);
    m.speed_amp.push_back(tr.speed_amp);
    m.spacing_amp.push_back(tr.follower ? tr.spacing_amp : NAN);
    double& lo = tr.follower ? m.follower_speed_min : m.leader_speed_min;
    double& hi = tr.follower ? m.follower_speed_max : m.leader_speed_max;
    lo = std::min(lo, tr.v_min);
    hi = std::max(hi, tr.v_max);
  }
  return m;
}

PlatoonSafety ReadPlatoonSafety(const nlohmann::ordered_json& summary) {
  PlatoonSafety s;
  if (summary.contains("collisions") && summary["collisions"].is_array()) {
    s.collisions = summary["collisions"].size();
    for (const auto& c : summary["collisions"]) {
      const double t = c.value("time", static_cast<double>(NAN));
      if (std::isnan(s.first_collision_s) || t < s.first_collision_s) s.first_collision_s = t;
    }
  }
  if (summary.contains("safety")) {
    const auto& j = summary["safety"]["network"]["min_ttc_s"];
    if (j.is_number()) s.min_ttc_s = j.get<double>();
  }
  return s;
}

}  // namespace accattack::cli
