#include "io/recorder.h"

#include <charconv>
#include <cmath>

#include "util/error.h"

namespace accattack {

namespace {
void AppendNumber(std::string& line, double x) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  line.append(buf, end);
}
}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& csv_path)
    : csv_path_(csv_path), csv_(csv_path, std::ios::binary | std::ios::trunc) {
  if (!csv_) throw SimulationError("cannot write " + csv_path.string());
  csv_ << "time,vehicle,lane,pos_m,speed_mps,accel_mps2,spacing_m,rel_speed_mps,"
          "perceived_spacing_m,perceived_rel_speed_mps,attack_active\n";
}

void RunRecorder::Record(const TrajectoryRow& row) {
  line_.clear();
  AppendNumber(line_, row.t);
  line_ += ',';
  line_ += row.vehicle;
  line_ += ',';
  line_ += row.lane;
  line_ += ',';
  AppendNumber(line_, row.pos);
  line_ += ',';
  AppendNumber(line_, row.speed);
  line_ += ',';
  AppendNumber(line_, row.accel);
  line_ += ',';
  if (row.truth.has_leader) {
    AppendNumber(line_, row.truth.s);
    line_ += ',';
    AppendNumber(line_, row.truth.dv);
  } else {
    line_ += ',';
  }
  line_ += ',';
  if (row.control && row.control->perceived.has_leader) {
    AppendNumber(line_, row.control->perceived.s);
    line_ += ',';
    AppendNumber(line_, row.control->perceived.dv);
  } else {
    line_ += ',';
  }
  line_ += ',';
  if (row.control) line_ += row.control->attack_active ? '1' : '0';
  line_ += '\n';
  csv_ << line_;
  ++rows_;

  trajectory_.vehicles[row.vehicle].Append(row.t, row.speed, row.accel);
  if (row.control) {
    AccStats& st = acc_stats_[row.vehicle];
    if (row.control->attack_active) {
      ++st.attacked_steps;
      attacked_observations_[row.vehicle].push_back(row.control->truth);
    }
    if (row.control->nonfinite_perceived) ++st.nonfinite_perceived;
  }
}

void RunRecorder::RecordCollision(const CollisionEvent& event) {
  for (const auto& c : collisions_) {
    if (c.collider == event.collider && c.victim == event.victim) return;
  }
  collisions_.push_back(event);
}

void RunRecorder::Close() {
  csv_.flush();
  if (!csv_) throw SimulationError("writing " + csv_path_.string() + " failed");
  csv_.close();
}

}  // namespace accattack
