#include "session/recorder.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "metrics/metrics.h"
#include "util/csv.h"
#include "util/error.h"

namespace accattack {

namespace {
void AppendNumber(std::string& line, double x) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, end);
}

// What the car-following law was fed at this row's step: the perception without mitigation,
// the decision stage's input with one; null when no law ran (not an ACC row; the brake
// manoeuvre commands its acceleration itself).
const Observation* FedToLaw(const TrajectoryRow& row) {
  if (!row.control) return nullptr;
  if (row.mitigation == nullptr) return &row.control->perceived;
  return row.mitigation->decision.accel ? nullptr : &row.mitigation->decision.input;
}

// ",s,dv" of an observation with a leader, ",," otherwise.
void AppendPair(std::string& line, const Observation* o) {
  line += ',';
  if (o != nullptr && o->has_leader) {
    AppendNumber(line, o->s);
    line += ',';
    AppendNumber(line, o->dv);
  } else {
    line += ',';
  }
}
}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& csv_path, FuelEnvelope fuel_envelope,
                         const std::vector<std::string>& alarm_columns, bool fallback_column,
                         std::optional<SafetyThresholds> safety)
    : csv_path_(csv_path),
      fuel_envelope_(fuel_envelope),
      alarm_columns_(alarm_columns.size()),
      fallback_column_(fallback_column),
      safety_(std::move(safety)) {
  if (csv_path_.empty()) return;
  csv_.open(csv_path, std::ios::binary | std::ios::trunc);
  if (!csv_) throw SimulationError("cannot write " + csv_path.string());
  csv_ << "time,vehicle,lane,pos_m,speed_mps,accel_mps2,spacing_m,rel_speed_mps,"
          "perceived_spacing_m,perceived_rel_speed_mps,attack_active,law_spacing_m,"
          "law_rel_speed_mps,beacon_speed_mps,beacon_accel_mps2,beacon_age_s";
  for (const auto& id : alarm_columns) csv_ << ',' << CsvField("alarm_" + id);
  if (fallback_column_) csv_ << ",fallback";
  if (safety_) csv_ << ",ttc_s";
  csv_ << '\n';
}

void RunRecorder::KeepSeriesOnlyFor(std::vector<std::string> vehicles) {
  keep_all_series_ = false;
  keep_series_ = std::move(vehicles);
  std::sort(keep_series_.begin(), keep_series_.end());
}

VehicleSeries* RunRecorder::SeriesFor(const std::string& id) {
  if (!keep_all_series_ && !std::binary_search(keep_series_.begin(), keep_series_.end(), id)) {
    return nullptr;
  }
  return &trajectory_.vehicles[id];  // std::map: the address stays valid
}

double RunRecorder::speed_std() const {
  if (speed_n_ < 2) return NAN;
  const double n = static_cast<double>(speed_n_);
  const double var = (speed_sq_sum_ - speed_sum_ * speed_sum_ / n) / (n - 1.0);
  return std::sqrt(std::max(0.0, var));
}

void RunRecorder::Aggregate(const TrajectoryRow& row, VehicleRecord& r) {
  VehicleAggregate& agg = r.agg;
  const double rate = VtMicroFuelRate(row.speed, row.accel, fuel_envelope_);
  if (fuel_envelope_.Outside(row.speed, row.accel)) {
    ++agg.fuel_extrapolated_samples;
    ++fuel_extrapolated_;
  }
  if (agg.samples == 0) {
    agg.depart = row.t;
  } else if (agg.restart) {
    agg.restart = false;  // a teleport: nothing driven since the last sample
  } else {
    const double dt = row.t - agg.last_t;
    agg.fuel_l += 0.5 * dt * (agg.last_rate + rate);
    agg.distance_m += 0.5 * dt * (agg.last_v + row.speed);
  }
  agg.last_t = row.t;
  agg.last_v = row.speed;
  agg.last_rate = rate;
  agg.min_speed = std::min(agg.min_speed, row.speed);
  ++agg.samples;
  ++speed_n_;
  speed_sum_ += row.speed;
  speed_sq_sum_ += row.speed * row.speed;
  if (r.series != nullptr) r.series->Append(row.t, row.speed, row.accel);
  if (!row.control) return;
  if (!r.acc) r.acc.emplace();
  AccStats& st = *r.acc;
  if (row.controller != nullptr) st.controller = row.controller;
  if (row.attack != nullptr) st.attack = row.attack;
  // Every attacked vehicle has a stealth measurement, also one whose attack never switched on.
  if (!r.stealth && st.attack != nullptr && st.controller != nullptr) {
    r.stealth.emplace(*st.attack, st.controller->law());
  }
  if (row.control->attack_active) {
    ++st.attacked_steps;
    if (r.stealth) r.stealth->Add(row.control->truth, row.control->clock, row.control->v2v);
  }
  if (row.control->nonfinite_perceived) ++st.nonfinite_perceived;
  if (row.control->nonfinite_accel) ++st.nonfinite_accel;
  if (row.stage_nonfinite_accel) ++st.nonfinite_accel;  // the step before, between its samples
  if (row.supervisor_intervened) ++st.supervisor_interventions;
  if (row.sumo_override) ++st.sumo_overrides;
  if (row.junction_braking) ++st.junction_braking_steps;
  if (row.junction_supervised) ++st.junction_supervised_steps;
  if (row.control->safe_speed_capped) ++st.safe_speed_capped_steps;
  if (row.beyond_emergency_decel) ++st.beyond_emergency_decel_steps;
  if (row.mitigation != nullptr) {
    if (!st.mitigation) st.mitigation.emplace();
    st.mitigation->Add(*row.mitigation, row.t, row.control->attack_active, row.control->truth);
  }
  st.supervised = st.supervised || row.supervised;
  if (safety_) {
    if (!st.safety) st.safety.emplace();
    st.safety->Add(row.t, row.truth, &row.control->perceived, *safety_);
  }
}

void RunRecorder::Record(const TrajectoryRow& row, VehicleRecord& r, bool write_row,
                         const std::vector<std::uint8_t>* alarms) {
  Aggregate(row, r);  // every vehicle, whatever is written
  if (write_row && csv_.is_open()) WriteRow(row, alarms);
}

void RunRecorder::Record(const TrajectoryRow& row, bool write_row,
                         const std::vector<std::uint8_t>* alarms) {
  auto it = by_id_.find(row.vehicle);
  if (it == by_id_.end()) {
    it = by_id_.emplace(std::string(row.vehicle), VehicleRecord{}).first;
    it->second.series = SeriesFor(it->first);
  }
  Record(row, it->second, write_row, alarms);
}

void RunRecorder::WriteRow(const TrajectoryRow& row, const std::vector<std::uint8_t>* alarms) {
  line_.clear();
  AppendNumber(line_, row.t);
  line_ += ',';
  AppendCsvField(line_, row.vehicle);
  line_ += ',';
  AppendCsvField(line_, row.lane);
  line_ += ',';
  AppendNumber(line_, row.pos);
  line_ += ',';
  AppendNumber(line_, row.speed);
  line_ += ',';
  AppendNumber(line_, row.accel);
  AppendPair(line_, &row.truth);
  AppendPair(line_, row.control ? &row.control->perceived : nullptr);
  line_ += ',';
  if (row.control) line_ += row.control->attack_active ? '1' : '0';
  AppendPair(line_, FedToLaw(row));
  // The beacon the cooperative law was fed (after a V2V attack), or on a vehicle whose law reads
  // none the one its crosscheck's observer link received; empty when none.
  const V2vInput* beacon = nullptr;
  if (row.control && row.control->v2v_perceived.received) beacon = &row.control->v2v_perceived;
  if (row.control && beacon == nullptr && row.observed_beacon.received) beacon = &row.observed_beacon;
  if (beacon != nullptr) {
    const V2vInput& b = *beacon;
    line_ += ',';
    AppendNumber(line_, b.leader_speed);
    line_ += ',';
    AppendNumber(line_, b.leader_accel);
    line_ += ',';
    AppendNumber(line_, b.age_s);
  } else {
    line_ += ",,,";
  }
  for (size_t j = 0; j < alarm_columns_; ++j) {
    line_ += ',';
    if (alarms != nullptr && j < alarms->size()) line_ += (*alarms)[j] ? '1' : '0';
  }
  if (fallback_column_) {
    line_ += ',';
    if (row.mitigation != nullptr) line_ += row.mitigation->fallback ? '1' : '0';
  }
  if (safety_) {  // the true TTC of an ACC row, empty when not closing within the range
    line_ += ',';
    const double ttc = row.control ? TimeToCollision(row.truth, safety_->range_m) : NAN;
    if (!std::isnan(ttc)) AppendNumber(line_, ttc);
  }
  line_ += '\n';
  csv_ << line_;
  ++rows_;
}

void RunRecorder::Finish(const std::string& id, VehicleRecord&& r) {
  r.series = nullptr;
  finished_.insert_or_assign(id, std::move(r));
}

std::optional<VehicleRecord> RunRecorder::Reopen(const std::string& id) {
  const auto it = finished_.find(id);
  if (it == finished_.end()) return std::nullopt;
  VehicleRecord r = std::move(it->second);
  finished_.erase(it);
  r.series = SeriesFor(id);
  return r;
}

void RunRecorder::RecordCollision(const CollisionEvent& event) {
  for (const auto& c : collisions_) {
    if (c.collider == event.collider && c.victim == event.victim) return;
  }
  collisions_.push_back(event);
}

void RunRecorder::Close() {
  for (auto& [id, r] : by_id_) Finish(id, std::move(r));
  by_id_.clear();
  if (!csv_.is_open()) return;
  csv_.flush();
  if (!csv_) throw SimulationError("writing " + csv_path_.string() + " failed");
  csv_.close();
}

}  // namespace accattack
