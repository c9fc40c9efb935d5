#pragma once

#include <optional>

namespace accattack {

// A message attack (issue 32, docs/attacks.md "Message attacks"): what the attacked receiver's
// law links deliver while its attack is on (the attack's window, schedule and vehicles; a
// message attack is on or off, its time profile weights only value functions). The channel
// stage (channel/message_stage.h) applies it to the beacons its radio delivered, so the law,
// the detectors and the fusion read the same attacked beacons.
struct MessageAttack {
  enum class Kind {
    kDelay,  // every beacon arrives delay_s + delay_rate tau later (tau: time since onset)
    kJam,    // each beacon is lost with probability loss (1: barrage, every one)
    kFreeze,  // the last beacon before the onset repeated as if fresh
    kReplay,  // the beacon sent delay_s earlier re-sent as fresh
  };
  // Which of the receiver's law links it takes (LinkTopology); none: every one.
  enum class From { kEvery, kPredecessor, kPlatoonLeader };
  Kind kind = Kind::kDelay;
  From from = From::kEvery;
  double delay_s = 0.0;     // messageDelay [s], >= 0 (replay: the recording's age, > 0)
  double delay_rate = 0.0;  // messageDelayRate [s/s] in [0, 1): the delay grows by this per s
  double loss = 1.0;        // jam: messageLoss in (0, 1]
};

inline const char* ToString(MessageAttack::Kind kind) {
  switch (kind) {
    case MessageAttack::Kind::kDelay: return "delay";
    case MessageAttack::Kind::kJam: return "jam";
    case MessageAttack::Kind::kFreeze: return "freeze";
    case MessageAttack::Kind::kReplay: return "replay";
  }
  return "?";
}

}  // namespace accattack
