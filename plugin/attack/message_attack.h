#pragma once

#include <optional>

namespace accattack {

// A message attack (issue 32, docs/experiments.md "Message attacks"): what the attacked
// receiver's links deliver while its attack is on (the attack's window, schedule and vehicles;
// a message attack is on or off, its time profile weights only value functions). The channel
// stage (channel/message_stage.h) applies it to the beacons its radio delivered, so the law,
// the detectors and the fusion read the same attacked beacons. The content falsifications
// (eventualStop ... randomPosOffset) are F2MD's misbehaviour types, seen from the receiver: its
// sender's beacons arrive as if that sender misbehaved.
struct MessageAttack {
  enum class Kind {
    kDelay,  // every beacon arrives delay_s + delay_rate tau later (tau: time since onset)
    kJam,    // each beacon is lost with probability loss (1: barrage, every one)
    kFreeze,  // the last beacon before the onset repeated as if fresh
    kReplay,  // the beacon sent delay_s earlier re-sent as fresh
    kEventualStop,  // speed 0, acceleration 0, the position of the last beacon before the onset
    kConstSpeed,         // speed = value
    kConstSpeedOffset,   // speed + value
    kRandomSpeed,        // speed uniform in [0, range], per beacon
    kRandomSpeedOffset,  // speed + uniform in [-range, range], per beacon
    kConstPos,           // position = (value, value_y)
    kConstPosOffset,     // position + (value, value_y)
    kRandomPos,          // position uniform in [0, range] x [0, range_y], per beacon
    kRandomPosOffset,    // position + uniform in [-range, range] x [-range_y, range_y]
    kGhost,  // a Sybil claiming to be the sender, on its own track (ghost_*)
  };
  // Which of the receiver's law links it takes (LinkTopology); none: every one.
  enum class From { kEvery, kPredecessor, kPlatoonLeader };
  Kind kind = Kind::kDelay;
  From from = From::kEvery;
  double delay_s = 0.0;     // messageDelay [s], >= 0 (replay: the recording's age, > 0)
  double delay_rate = 0.0;  // messageDelayRate [s/s] in [0, 1): the delay grows by this per s
  double loss = 1.0;        // jam: messageLoss in (0, 1]
  // messageValue: constSpeed [m/s] >= 0, constSpeedOffset [m/s]; constPos, constPosOffset:
  // "x,y" [m] (value, value_y).
  double value = 0.0;
  double value_y = 0.0;
  // messageRange: randomSpeed, randomSpeedOffset [m/s] > 0; randomPos, randomPosOffset: "x,y"
  // [m], each >= 0, not both 0 (range, range_y).
  double range = 0.0;
  double range_y = 0.0;
  // ghost: ghostGap [m] (its front bumper ahead of the true sender's at the anchor, along the
  // receiver -> sender direction; < 0: between them), ghostDecel [m/s^2] >= 0 (0: constant
  // speed), ghostMode="replace" (the true sender's beacons dropped; default "add": both arrive).
  double ghost_gap_m = 0.0;
  double ghost_decel = 0.0;
  bool ghost_replace = false;
};

inline const char* ToString(MessageAttack::Kind kind) {
  switch (kind) {
    case MessageAttack::Kind::kDelay: return "delay";
    case MessageAttack::Kind::kJam: return "jam";
    case MessageAttack::Kind::kFreeze: return "freeze";
    case MessageAttack::Kind::kReplay: return "replay";
    case MessageAttack::Kind::kEventualStop: return "eventualStop";
    case MessageAttack::Kind::kConstSpeed: return "constSpeed";
    case MessageAttack::Kind::kConstSpeedOffset: return "constSpeedOffset";
    case MessageAttack::Kind::kRandomSpeed: return "randomSpeed";
    case MessageAttack::Kind::kRandomSpeedOffset: return "randomSpeedOffset";
    case MessageAttack::Kind::kConstPos: return "constPos";
    case MessageAttack::Kind::kConstPosOffset: return "constPosOffset";
    case MessageAttack::Kind::kRandomPos: return "randomPos";
    case MessageAttack::Kind::kRandomPosOffset: return "randomPosOffset";
    case MessageAttack::Kind::kGhost: return "ghost";
  }
  return "?";
}

}  // namespace accattack
