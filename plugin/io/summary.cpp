#include "io/summary.h"

#include "analysis/measured_stealth.h"
#include "metrics/metrics.h"
#include "util/version.h"

namespace accattack {

nlohmann::ordered_json BuildSummary(const Experiment& exp, const RunRecorder& rec,
                                    const RunInfo& info) {
  nlohmann::ordered_json j;
  j["tool"] = "acc-attack";
  j["version"] = kVersion;
  j["complete"] = true;
  j["engine"] = info.engine;
  j["experiment"] = exp.file.string();
  j["attacks_file"] = exp.attacks.file.string();
  j["step_length_s"] = exp.step_length;
  j["end_s"] = info.simulated_end;
  const Trajectory& traj = rec.trajectory();

  nlohmann::ordered_json fuel = nlohmann::ordered_json::object();
  nlohmann::ordered_json vmin = nlohmann::ordered_json::object();
  for (const auto& [id, series] : traj.vehicles) {
    fuel[id] = FuelLitres(series);
    vmin[id] = MinSpeed(series);
  }
  if (exp.metrics) {
    const MetricsSpec& m = *exp.metrics;
    j["asv_mps"] = AverageSpeedVariation(traj, m.asv_vehicles, m.asv_begin, m.asv_end,
                                         m.reference_speed);
    j["asv_vehicles"] = m.asv_vehicles;
    j["asv_window_s"] = {m.asv_begin, m.asv_end};
    double sum = 0.0;
    for (const auto& v : m.asv_vehicles) sum += fuel[v].get<double>();
    j["fuel_mean_l"] = sum / static_cast<double>(m.asv_vehicles.size());
  } else {
    j["asv_mps"] = nullptr;
    j["fuel_mean_l"] = nullptr;
  }
  j["fuel_l"] = fuel;
  j["speed_min_mps"] = vmin;
  nlohmann::ordered_json col = nlohmann::ordered_json::array();
  for (const auto& c : rec.collisions()) {
    col.push_back({{"time", c.time}, {"collider", c.collider}, {"victim", c.victim}});
  }
  j["collisions"] = col;
  nlohmann::ordered_json acc = nlohmann::ordered_json::object();
  long nonfinite = 0;
  for (const auto& [id, st] : rec.acc_stats()) {
    const SensorAttack* a = exp.attacks.ForVehicle(id);
    acc[id] = {{"attack", a ? nlohmann::ordered_json(a->id()) : nlohmann::ordered_json(nullptr)},
               {"attacked_steps", st.attacked_steps},
               {"nonfinite_perceived_samples", st.nonfinite_perceived}};
    nonfinite += st.nonfinite_perceived;
  }
  j["acc_vehicles"] = acc;
  // issue 3: how stealthy each applied attack really was, at the measurements actually seen.
  nlohmann::ordered_json stealth = nlohmann::ordered_json::object();
  const std::vector<Observation> no_samples;
  for (const auto& [id, st] : rec.acc_stats()) {
    const SensorAttack* a = exp.attacks.ForVehicle(id);
    const AccController* ctl = exp.ControllerFor(id);
    if (a == nullptr || ctl == nullptr) continue;
    const auto it = rec.attacked_observations().find(id);
    const auto& samples = it == rec.attacked_observations().end() ? no_samples : it->second;
    stealth[id] = MeasuredStealthToJson(MeasureStealth(*a, ctl->law(), samples));
  }
  j["stealth"] = stealth;
  j["nonfinite_perceived_samples"] = nonfinite;
  j["trajectory_rows"] = rec.rows();
  j["command"] = info.command_line;
  return j;
}

}  // namespace accattack
