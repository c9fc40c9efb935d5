#include "io/summary.h"

#include <cmath>

#include "analysis/measured_stealth.h"
#include "metrics/metrics.h"
#include "util/csv.h"
#include "util/error.h"
#include "util/version.h"

namespace accattack {

nlohmann::ordered_json BuildSummary(const Experiment& exp, const RunRecorder& rec,
                                    const RunInfo& info) {
  nlohmann::ordered_json j;
  j["tool"] = "acc-attack";
  j["version"] = kVersion;
  j["complete"] = true;
  j["engine"] = info.engine;
  if (!info.transport.empty()) j["transport"] = info.transport;
  j["experiment"] = exp.file.string();
  j["attacks_file"] = exp.attacks.file.string();
  j["step_length_s"] = exp.step_length;
  j["end_s"] = info.simulated_end;
  const FuelEnvelope& env = rec.fuel_envelope();
  j["fuel_envelope"] = {{"speed_max_mps", env.speed_max_mps},
                        {"accel_min_mps2", env.accel_min_mps2},
                        {"accel_max_mps2", env.accel_max_mps2}};
  j["fuel_extrapolated_samples"] = rec.fuel_extrapolated_samples();
  const Trajectory& traj = rec.trajectory();

  nlohmann::ordered_json fuel = nlohmann::ordered_json::object();
  nlohmann::ordered_json vmin = nlohmann::ordered_json::object();
  for (const auto& [id, agg] : rec.vehicles()) {
    fuel[id] = agg.fuel_l;  // == FuelLitres(series) (same trapezoid sum, same order)
    vmin[id] = agg.min_speed;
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
    const SensorAttack* a = st.attack ? st.attack : exp.attacks.ForVehicle(id);
    acc[id] = {{"attack", a ? nlohmann::ordered_json(a->id()) : nlohmann::ordered_json(nullptr)},
               {"attacked_steps", st.attacked_steps},
               {"nonfinite_perceived_samples", st.nonfinite_perceived},
               {"supervised", st.supervised},
               {"supervisor_interventions", st.supervisor_interventions},
               {"sumo_overrides", st.sumo_overrides},
               {"junction_braking_steps", st.junction_braking_steps},
               {"junction_supervised_steps", st.junction_supervised_steps}};
    nonfinite += st.nonfinite_perceived;
  }
  j["acc_vehicles"] = acc;
  // issue 3: how stealthy each applied attack really was, at the measurements actually seen.
  nlohmann::ordered_json stealth = nlohmann::ordered_json::object();
  const std::vector<Observation> no_samples;
  for (const auto& [id, st] : rec.acc_stats()) {
    const SensorAttack* a = st.attack ? st.attack : exp.attacks.ForVehicle(id);
    const AccController* ctl = st.controller ? st.controller : exp.ControllerFor(id);
    if (a == nullptr || ctl == nullptr) continue;
    const auto it = rec.attacked_observations().find(id);
    const auto& samples = it == rec.attacked_observations().end() ? no_samples : it->second;
    stealth[id] = MeasuredStealthToJson(MeasureStealth(*a, ctl->law(), samples));
  }
  j["stealth"] = stealth;
  j["nonfinite_perceived_samples"] = nonfinite;

  // Network-level metrics (issue 6): every vehicle's aggregates, whatever rows were written.
  long departed = 0, arrived = 0, teleported = 0, hard_braking_vehicles = 0, hard_braking = 0;
  double travel_sum = 0.0, loss_sum = 0.0, fuel_total = 0.0, distance_total = 0.0;
  long loss_n = 0;
  for (const auto& [id, v] : rec.vehicles()) {
    ++departed;
    fuel_total += v.fuel_l;
    distance_total += v.distance_m;
    hard_braking += v.hard_braking_steps;
    hard_braking_vehicles += v.hard_braking_steps > 0;
    teleported += v.teleported;
    if (!std::isnan(v.arrive)) {
      ++arrived;
      travel_sum += v.arrive - v.depart;
      if (!std::isnan(v.time_loss_s)) {
        loss_sum += v.time_loss_s;
        ++loss_n;
      }
    }
  }
  const double span_h = (info.simulated_end - info.simulated_begin) / 3600.0;
  nlohmann::ordered_json net;
  net["vehicles_departed"] = departed;
  net["vehicles_arrived"] = arrived;
  net["vehicles_teleported"] = teleported;
  net["mean_travel_time_s"] = arrived ? nlohmann::ordered_json(travel_sum / static_cast<double>(arrived)) : nullptr;
  net["mean_time_loss_s"] = loss_n ? nlohmann::ordered_json(loss_sum / static_cast<double>(loss_n)) : nullptr;
  net["throughput_vph"] = span_h > 0 ? nlohmann::ordered_json(static_cast<double>(arrived) / span_h) : nullptr;
  nlohmann::ordered_json det = nlohmann::ordered_json::object();
  for (const auto& [loop, n] : info.detector_vehicles) {
    det[loop] = {{"vehicles", n}, {"vph", span_h > 0 ? static_cast<double>(n) / span_h : 0.0}};
  }
  net["detectors"] = det;
  net["speed_mean_mps"] = rec.speed_samples() ? nlohmann::ordered_json(rec.speed_mean()) : nullptr;
  net["speed_std_mps"] = rec.speed_samples() > 1 ? nlohmann::ordered_json(rec.speed_std()) : nullptr;
  net["fuel_total_l"] = fuel_total;
  net["fuel_l_per_vehicle_km"] =
      distance_total > 0 ? nlohmann::ordered_json(fuel_total / (distance_total / 1000.0)) : nullptr;
  net["fuel_l_per_100km"] =
      distance_total > 0 ? nlohmann::ordered_json(100.0 * fuel_total / (distance_total / 1000.0))
                         : nullptr;
  net["distance_total_km"] = distance_total / 1000.0;
  net["hard_braking_steps"] = hard_braking;
  net["hard_braking_vehicles"] = hard_braking_vehicles;
  net["collisions"] = rec.collisions().size();
  long attacked_vehicles = 0;
  for (const auto& [id, st] : rec.acc_stats()) {
    attacked_vehicles += (st.attack != nullptr || exp.attacks.ForVehicle(id) != nullptr);
  }
  long interventions = 0, overrides = 0, junction_braking = 0, supervised = 0,
       junction_supervised = 0;
  for (const auto& [id, st] : rec.acc_stats()) {
    interventions += st.supervisor_interventions;
    overrides += st.sumo_overrides;
    junction_braking += st.junction_braking_steps;
    junction_supervised += st.junction_supervised_steps;
    supervised += st.supervised;
  }
  net["supervised_acc_vehicles"] = supervised;
  net["supervisor_interventions"] = interventions;
  net["sumo_overrides"] = overrides;
  net["junction_braking_steps"] = junction_braking;
  net["junction_supervised_steps"] = junction_supervised;
  net["acc_vehicles"] = rec.acc_stats().size();
  net["attacked_vehicles"] = attacked_vehicles;
  // Stealth aggregates: share of attacked samples that satisfied the conditions, pooled.
  long pooled = 0;
  double rdc_ok = 0.0;
  for (const auto& [id, s] : stealth.items()) {
    if (s.contains("samples") && s.contains("fraction_in_set") &&
        s["fraction_in_set"].is_number()) {
      const long n = s["samples"].get<long>();
      pooled += n;
      rdc_ok += static_cast<double>(n) * s["fraction_in_set"].get<double>();
    }
  }
  net["attacked_samples"] = pooled;
  net["fraction_attacked_samples_in_set"] =
      pooled ? nlohmann::ordered_json(rdc_ok / static_cast<double>(pooled)) : nullptr;
  j["network"] = net;
  nlohmann::ordered_json missing = nlohmann::ordered_json::array();
  for (const auto& m : info.never_departed) {
    missing.push_back({{"vehicle", m.vehicle}, {"named_at", m.where}});
  }
  j["named_vehicles_not_departed"] = missing;
  j["invalid_samples_dropped"] = info.invalid_samples_dropped;
  j["trajectory_rows"] = rec.rows();
  j["command"] = info.command_line;
  return j;
}

std::string FormatVehiclesCsv(const RunRecorder& rec) {
  std::string out =
      "vehicle,type,acc,attack,depart_s,arrive_s,travel_time_s,time_loss_s,fuel_l,distance_m,"
      "min_speed_mps,hard_braking_steps,teleported,fuel_extrapolated_samples\n";
  auto num = [](double x) { return std::isnan(x) ? std::string() : FormatNumber(x); };
  for (const auto& [id, v] : rec.vehicles()) {
    const auto st = rec.acc_stats().find(id);
    const bool acc = st != rec.acc_stats().end();
    const std::string attack = acc && st->second.attack ? st->second.attack->id() : "";
    out += CsvField(id) + "," + CsvField(v.type) + "," + (acc ? "1" : "0") + "," +
           CsvField(attack) + "," + num(v.depart) +
           "," + num(v.arrive) + "," + num(std::isnan(v.arrive) ? NAN : v.arrive - v.depart) +
           "," + num(v.time_loss_s) + "," + num(v.fuel_l) + "," + num(v.distance_m) + "," +
           num(v.min_speed) + "," + std::to_string(v.hard_braking_steps) + "," +
           (v.teleported ? "1" : "0") + "," + std::to_string(v.fuel_extrapolated_samples) + "\n";
  }
  return out;
}

}  // namespace accattack
