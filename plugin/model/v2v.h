#pragma once

namespace accattack {

// Whose beacons a cooperative law's link hears (CarFollowingLaw::BeaconTopology, the V2V
// channel's LinkSpec::topology). kPredecessor: the vehicle ahead (the receiver's leader).
// kPlatoonLeader: the head of the receiver's platoon, the first vehicle of the unbroken string
// of beacon senders ahead of it (docs/laws.md, "The platoon leader"); Plexe's leader data.
enum class LinkTopology { kPredecessor, kPlatoonLeader };

// What a vehicle's law receives from its leader over V2V in one step (true or falsified
// beacon): the newest beacon of its link in the V2V channel (channel/v2v_channel.h,
// V2vChannel::LawInput), falsified by the attack stage.
// SUMO 1.15's CACC (MSCFModel_CACC.cpp, speedGapControl) "receives" exactly when the leader
// is itself a CACC vehicle and then uses the leader's speed; it never reads the leader's
// acceleration (docs/laws.md, "How SUMO 1.15 computes ACC/CACC per step").
struct V2vInput {
  bool received = false;      // false: no beacon this step (leader not cooperative, loss)
  double leader_speed = 0.0;  // the leader's speed v_l [m/s], meaningful when received
  double leader_accel = 0.0;  // the leader's acceleration a_l [m/s^2], meaningful when received
  double age_s = 0.0;         // how long ago the leader sent it [s] (steps times dt), when received
};

// The V2V receiver of a cooperative controller (<controller model="CACC" beaconRate ...>): its
// law's link in the V2V channel (channel/v2v_channel.h), whose beacons the vehicle's crosscheck
// detector and fusion fallback read too.
// The defaults are SUMO 1.15's CACC, which reads the leader's state of the same step: a beacon
// every 0.1 s step, no latency, no loss.
struct V2vLinkParams {
  double rate_hz = 10.0;    // beacons per second (beaconRate) [Hz], in (0, 1000]
  double latency_s = 0.0;   // delivery delay (beaconLatency) [s], in [0, 10]
  double loss = 0.0;        // probability that a beacon is lost (beaconLoss), in [0, 1)
  // The law uses the newest beacon of its current leader while it is at most this old
  // (beaconTimeout) [s], in (0, 60]; older, or none: the law's radar-only fallback.
  double timeout_s = 1.0;

  // Throws InvalidInput naming the field, value and violated constraint.
  void Validate() const;
};

}  // namespace accattack
