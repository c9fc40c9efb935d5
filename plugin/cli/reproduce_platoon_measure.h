#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "session/recorder.h"

namespace accattack::cli {

// The platoon section's measures of one run (docs/platoon.md): string stability measured on
// the string's vehicles, front first, over the window [begin, end):
//   speed error amplitude   A_i = max_t |v_i(t) − v*|            (v*: the <metrics> referenceSpeed)
//   spacing error amplitude E_i = max_t |s_i(t) − s_eq,i(v_i(t))| (followers; their law's equilibrium)
// and over the whole run the smallest bumper-to-bumper spacing of a follower.
struct PlatoonMeasures {
  std::vector<std::string> vehicles;  // front first: the leader(s), then followers by position
  std::vector<double> speed_amp;      // A_i [m/s], per vehicle
  std::vector<double> spacing_amp;    // E_i [m] (NaN for the front vehicle)
  double follower_speed_min = std::numeric_limits<double>::infinity();  // in the window [m/s]
  double follower_speed_max = -std::numeric_limits<double>::infinity();
  double leader_speed_min = std::numeric_limits<double>::infinity();
  double leader_speed_max = -std::numeric_limits<double>::infinity();
  double min_spacing = std::numeric_limits<double>::infinity();  // [m], whole run

  // max_i A_i / A_{i−1}, i ≥ 1; NaN with fewer than two vehicles.
  double SpeedGain() const;
  // A_last / A_0: the whole string's.
  double StringSpeedGain() const;
  // max_i E_i / E_{i−1}, i ≥ 2 (the first follower's error has no predecessor's to compare).
  double SpacingGain() const;
};

// Collects PlatoonMeasures from a run's rows (RunOptions::on_row).
class PlatoonCollector {
 public:
  PlatoonCollector(double begin_s, double end_s, double reference_speed_mps)
      : begin_(begin_s), end_(end_s), v_ref_(reference_speed_mps) {}
  void Add(const TrajectoryRow& row);
  PlatoonMeasures Finish() const;

 private:
  struct Track {
    double last_pos = 0.0;  // at its last row: the string's order (one lane, no overtaking)
    bool follower = false;
    double speed_amp = 0.0, spacing_amp = 0.0;
    double v_min = std::numeric_limits<double>::infinity();
    double v_max = -std::numeric_limits<double>::infinity();
  };
  double begin_, end_, v_ref_;
  double min_spacing_ = std::numeric_limits<double>::infinity();
  std::map<std::string, Track, std::less<>> tracks_;
};

// From summary.json: the number of collisions and the first one's time (NaN: none), and the
// ACC vehicles' min TTC (safety.network.min_ttc_s; NaN: no approach below the measure's range).
struct PlatoonSafety {
  size_t collisions = 0;
  double first_collision_s = NAN;
  double min_ttc_s = NAN;
};
PlatoonSafety ReadPlatoonSafety(const nlohmann::ordered_json& summary);

}  // namespace accattack::cli
