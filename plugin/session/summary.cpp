#include "session/summary.h"

#include <cmath>

#include "analysis/measured_stealth.h"
#include "attack/sensor_attack.h"
#include "metrics/metrics.h"
#include "util/csv.h"
#include "util/error.h"
#include "util/version.h"

namespace accattack {

namespace {
using Json = nlohmann::ordered_json;

Json NumberOrNull(bool ok, double x) { return ok ? Json(x) : Json(nullptr); }

// What produced the run, and the per-vehicle figures of the paper's tables.
void AddRunAndVehicles(Json& j, const Experiment& exp, const RunRecorder& rec, const RunInfo& info) {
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
  Json fuel = Json::object();
  Json vmin = Json::object();
  for (const auto& [id, r] : rec.vehicles()) {
    fuel[id] = r.agg.fuel_l;  // == FuelLitres(series) (same trapezoid sum, same order)
    vmin[id] = r.agg.min_speed;
  }
  if (exp.metrics) {
    const MetricsSpec& m = *exp.metrics;
    j["asv_mps"] = AverageSpeedVariation(rec.trajectory(), m.asv_vehicles, m.asv_begin, m.asv_end,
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
  Json col = Json::array();
  for (const auto& c : rec.collisions()) {
    col.push_back({{"time", c.time}, {"collider", c.collider}, {"victim", c.victim}});
  }
  j["collisions"] = col;
}

// "acc_vehicles" and "stealth" (issue 3: how stealthy each applied attack really was, at the
// measurements actually seen).
void AddAccVehicles(Json& j, const RunRecorder& rec) {
  Json acc = Json::object();
  Json stealth = Json::object();
  long nonfinite = 0;
  for (const auto& [id, r] : rec.vehicles()) {
    if (!r.acc) continue;
    const AccStats& st = *r.acc;
    acc[id] = {{"attack", st.attack ? Json(st.attack->id()) : Json(nullptr)},
               {"attacked_steps", st.attacked_steps},
               {"nonfinite_perceived_samples", st.nonfinite_perceived},
               {"supervised", st.supervised},
               {"supervisor_interventions", st.supervisor_interventions},
               {"sumo_overrides", st.sumo_overrides},
               {"junction_braking_steps", st.junction_braking_steps},
               {"junction_supervised_steps", st.junction_supervised_steps},
               {"safe_speed_capped_steps", st.safe_speed_capped_steps},
               {"beyond_emergency_decel_steps", st.beyond_emergency_decel_steps}};
    // Only a controller that holds the speed at a non-finite acceleration runs on after one
    // (the default stops the run): the count is reported for its vehicles.
    if (st.controller != nullptr && st.controller->nonfinite_accel() == NonFiniteAccel::kHold) {
      acc[id]["nonfinite_accel_steps"] = st.nonfinite_accel;
    }
    nonfinite += st.nonfinite_perceived;
    if (r.stealth) stealth[id] = MeasuredStealthToJson(r.stealth->result());
  }
  j["acc_vehicles"] = acc;
  j["stealth"] = stealth;
  j["nonfinite_perceived_samples"] = nonfinite;
}

// Network-level metrics (issue 6) from every vehicle's aggregates, whatever rows were written.
void AddTraffic(Json& net, const RunRecorder& rec, const RunInfo& info) {
  long departed = 0, arrived = 0, teleported = 0, hard_braking_vehicles = 0, hard_braking = 0;
  double travel_sum = 0.0, loss_sum = 0.0, fuel_total = 0.0, distance_total = 0.0;
  long loss_n = 0;
  for (const auto& [id, r] : rec.vehicles()) {
    const VehicleAggregate& v = r.agg;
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
  net["vehicles_departed"] = departed;
  net["vehicles_arrived"] = arrived;
  net["vehicles_teleported"] = teleported;
  net["mean_travel_time_s"] = NumberOrNull(arrived > 0, travel_sum / static_cast<double>(arrived));
  net["mean_time_loss_s"] = NumberOrNull(loss_n > 0, loss_sum / static_cast<double>(loss_n));
  net["throughput_vph"] = NumberOrNull(span_h > 0, static_cast<double>(arrived) / span_h);
  Json det = Json::object();
  for (const auto& [loop, n] : info.detector_vehicles) {
    det[loop] = {{"vehicles", n}, {"vph", span_h > 0 ? static_cast<double>(n) / span_h : 0.0}};
  }
  net["detectors"] = det;
  net["speed_mean_mps"] = NumberOrNull(rec.speed_samples() > 0, rec.speed_mean());
  net["speed_std_mps"] = NumberOrNull(rec.speed_samples() > 1, rec.speed_std());
  net["fuel_total_l"] = fuel_total;
  net["fuel_l_per_vehicle_km"] =
      NumberOrNull(distance_total > 0, fuel_total / (distance_total / 1000.0));
  net["fuel_l_per_100km"] =
      NumberOrNull(distance_total > 0, 100.0 * fuel_total / (distance_total / 1000.0));
  net["distance_total_km"] = distance_total / 1000.0;
  net["hard_braking_steps"] = hard_braking;
  net["hard_braking_vehicles"] = hard_braking_vehicles;
  net["collisions"] = rec.collisions().size();
}

// The ACC fleet's figures: supervisor, junction rules, attacks and their pooled stealth.
void AddFleet(Json& net, const RunRecorder& rec, const Json& stealth) {
  long acc_vehicles = 0, attacked_vehicles = 0, interventions = 0, overrides = 0,
       junction_braking = 0, supervised = 0, junction_supervised = 0, capped = 0, beyond = 0;
  for (const auto& [id, r] : rec.vehicles()) {
    if (!r.acc) continue;
    const AccStats& st = *r.acc;
    ++acc_vehicles;
    attacked_vehicles += st.attack != nullptr;
    interventions += st.supervisor_interventions;
    overrides += st.sumo_overrides;
    junction_braking += st.junction_braking_steps;
    junction_supervised += st.junction_supervised_steps;
    supervised += st.supervised;
    capped += st.safe_speed_capped_steps;
    beyond += st.beyond_emergency_decel_steps;
  }
  net["supervised_acc_vehicles"] = supervised;
  net["supervisor_interventions"] = interventions;
  net["sumo_overrides"] = overrides;
  net["junction_braking_steps"] = junction_braking;
  net["junction_supervised_steps"] = junction_supervised;
  net["safe_speed_capped_steps"] = capped;
  net["beyond_emergency_decel_steps"] = beyond;
  net["acc_vehicles"] = acc_vehicles;
  net["attacked_vehicles"] = attacked_vehicles;
  // Stealth aggregates: share of attacked samples that satisfied the conditions, pooled.
  long pooled = 0;
  double in_set = 0.0;
  for (const auto& [id, s] : stealth.items()) {
    if (s.contains("samples") && s.contains("fraction_in_set") &&
        s["fraction_in_set"].is_number()) {
      const long n = s["samples"].get<long>();
      pooled += n;
      in_set += static_cast<double>(n) * s["fraction_in_set"].get<double>();
    }
  }
  net["attacked_samples"] = pooled;
  net["fraction_attacked_samples_in_set"] =
      NumberOrNull(pooled > 0, in_set / static_cast<double>(pooled));
}
}  // namespace

nlohmann::ordered_json BuildSummary(const Experiment& exp, const RunRecorder& rec,
                                    const RunInfo& info) {
  Json j;
  AddRunAndVehicles(j, exp, rec, info);
  AddAccVehicles(j, rec);
  Json net;
  AddTraffic(net, rec, info);
  AddFleet(net, rec, j["stealth"]);
  j["network"] = net;
  Json missing = Json::array();
  for (const auto& m : info.never_departed) {
    missing.push_back({{"vehicle", m.vehicle}, {"named_at", m.where}});
  }
  j["named_vehicles_not_departed"] = missing;
  j["invalid_samples_dropped"] = info.invalid_samples_dropped;
  j["trajectory_rows"] = rec.rows();
  j["command"] = info.command_line;
  return j;
}

nlohmann::ordered_json BuildRunSummary(const Experiment& exp, const RunRecorder& rec,
                                       const RunInfo& info, const DetectionMonitor* detection,
                                       double step_s) {
  nlohmann::ordered_json summary = BuildSummary(exp, rec, info);
  if (exp.noise.enabled()) {
    summary["noise"] = {{"spacing_m", exp.noise.sigma_s_m},
                        {"relative_speed_mps", exp.noise.sigma_dv_mps},
                        {"seed", exp.noise.seed}};
  }
  if (detection != nullptr) summary["detection"] = detection->ToJson();
  if (exp.mitigation) summary["mitigation"] = MitigationSummary(exp, rec);
  if (exp.safety) summary["safety"] = SafetySummary(*exp.safety, rec, info);
  if (info.engine == "ode") summary["step_length_s"] = step_s;  // the sampling step
  return summary;
}

namespace {
// Times are t0 + k dt in floating point: reported to 1e-9 s.
Json Time(double t) { return std::isfinite(t) ? Json(std::round(t * 1e9) / 1e9) : Json(nullptr); }

Json FallbackParameters(const MitigationSpec& m) {
  switch (m.action) {
    case FallbackKind::kTakeover: {
      const TakeoverParams& t = m.takeover;
      return {{"reaction_time_s", t.reaction_s}, {"v0_mps", t.idm.v0}, {"T_s", t.idm.T},
              {"s0_m", t.idm.s0}, {"a_mps2", t.idm.a}, {"b_mps2", t.idm.b},
              {"delta", t.idm.delta}, {"decel_max_mps2", t.decel_max_mps2}};
    }
    case FallbackKind::kConservative:
      return {{"extra_gap_m", m.conservative.extra_gap_m},
              {"extra_time_gap_s", m.conservative.extra_time_gap_s}};
    case FallbackKind::kFusion:
      return {{"beacon_detector", m.fusion.beacon_detector}, {"lookback_s", m.fusion.lookback_s},
              {"leader_accel_mps2", m.fusion.leader_accel_mps2}, {"sigmas", m.fusion.sigmas},
              {"exit", ToString(m.fusion.exit)}, {"exit_after_s", m.fusion.exit_after_s}};
    case FallbackKind::kBrake:
      return {{"decel_mps2", m.brake.decel_mps2}, {"speed_mps", m.brake.speed_mps}};
  }
  return Json::object();
}

Json FusionDrift(const RunRecorder& rec) {
  long steps = 0, beyond = 0, untrusted = 0, reanchors = 0, exits = 0;
  double max_bound = NAN, max_error = NAN, first_exit = NAN;
  for (const auto& [id, r] : rec.vehicles()) {
    if (!r.acc || !r.acc->mitigation) continue;
    const MitigationStats& m = *r.acc->mitigation;
    steps += m.fusion_steps;
    beyond += m.beyond_bound_steps;
    untrusted += m.untrusted_anchors;
    reanchors += m.reanchors;
    exits += m.fusion_exits;
    if (std::isfinite(m.first_fusion_exit_s) && !(first_exit <= m.first_fusion_exit_s)) {
      first_exit = m.first_fusion_exit_s;
    }
    if (std::isfinite(m.max_bound_m) && !(max_bound >= m.max_bound_m)) max_bound = m.max_bound_m;
    if (std::isfinite(m.max_error_m) && !(max_error >= m.max_error_m)) max_error = m.max_error_m;
  }
  return {{"steps", steps},
          {"max_bound_m", NumberOrNull(std::isfinite(max_bound), max_bound)},
          {"max_error_m", NumberOrNull(std::isfinite(max_error), max_error)},
          {"steps_beyond_bound", beyond},
          {"untrusted_anchors", untrusted},
          {"reanchors", reanchors},
          {"exits", exits},
          {"first_exit_s", Time(first_exit)}};
}
}  // namespace

nlohmann::ordered_json MitigationSummary(const Experiment& exp, const RunRecorder& rec) {
  const MitigationSpec& m = *exp.mitigation;
  Json j;
  j["detectors"] = m.detectors;
  j["action"] = ToString(m.action);
  j["hold_s"] = m.hold_s;
  j["clean_s"] = m.clean_s;
  j["parameters"] = FallbackParameters(m);
  long switched = 0, switches = 0, false_switches = 0, back = 0;
  double first = NAN, fallback_s = 0.0;
  Json vehicles = Json::object();
  for (const auto& [id, r] : rec.vehicles()) {
    if (!r.acc || !r.acc->mitigation || r.acc->mitigation->switches == 0) continue;
    const MitigationStats& v = *r.acc->mitigation;
    ++switched;
    switches += v.switches;
    false_switches += v.false_switches;
    back += v.switches_back;
    if (!(first <= v.first_switch_s)) first = v.first_switch_s;
    const double in_fallback = v.TimeInFallback(r.agg.last_t);
    fallback_s += in_fallback;
    vehicles[id] = {{"switches", v.switches},
                    {"false_switches", v.false_switches},
                    {"switches_back", v.switches_back},
                    {"first_switch_s", Time(v.first_switch_s)},
                    {"time_in_fallback_s", Time(in_fallback)}};
  }
  j["vehicles_switched"] = switched;
  j["switches"] = switches;
  j["first_switch_s"] = Time(first);
  j["time_in_fallback_s"] = Time(fallback_s);
  j["false_switches"] = false_switches;
  j["switches_back"] = back;
  if (m.action == FallbackKind::kFusion) j["fusion"] = FusionDrift(rec);
  j["vehicles"] = vehicles;
  return j;
}

std::string FormatVehiclesCsv(const RunRecorder& rec) {
  std::string out =
      "vehicle,type,acc,attack,depart_s,arrive_s,travel_time_s,time_loss_s,fuel_l,distance_m,"
      "min_speed_mps,hard_braking_steps,teleported,fuel_extrapolated_samples\n";
  auto num = [](double x) { return std::isnan(x) ? std::string() : FormatNumber(x); };
  for (const auto& [id, r] : rec.vehicles()) {
    const VehicleAggregate& v = r.agg;
    const bool acc = r.acc.has_value();
    const std::string attack = acc && r.acc->attack ? r.acc->attack->id() : "";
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
