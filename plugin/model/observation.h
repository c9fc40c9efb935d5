#pragma once

namespace accattack {

// What a vehicle's sensors report at one instant (true or falsified).
// seed eq. 2.3: dv = v_leader - v.
struct Observation {
  double s = 0.0;    // bumper-to-bumper spacing to the leader [m]
  double dv = 0.0;   // relative speed, leader minus own [m/s]
  double v = 0.0;    // own speed [m/s]
  bool has_leader = false;  // false: no leader within sensor range (s, dv meaningless)
};

}  // namespace accattack
