#pragma once

namespace accattack {

// What a vehicle receives from its leader over V2V in one step (true or falsified beacon).
// SUMO 1.15's CACC (MSCFModel_CACC.cpp, speedGapControl) "receives" exactly when the leader
// is itself a CACC vehicle and then uses the leader's speed; it never reads the leader's
// acceleration (docs/laws.md, "How SUMO 1.15 computes ACC/CACC per step").
struct V2vInput {
  bool received = false;      // false: no beacon this step (leader not cooperative, loss)
  double leader_speed = 0.0;  // the leader's speed v_l [m/s], meaningful when received
  double leader_accel = 0.0;  // the leader's acceleration a_l [m/s^2], meaningful when received
};

}  // namespace accattack
