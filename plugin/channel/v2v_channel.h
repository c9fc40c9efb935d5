#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "channel/beacon.h"
#include "model/v2v.h"

namespace accattack {

class SensorAttack;
struct AttackClock;

// One link's declaration (receiver's side).
struct LinkSpec {
  // kLaw: a cooperative law's link (<controller beaconRate ...>, model/v2v.h): hears only a
  // sender that sends beacons (a V2V law or a <profile beacons="true">), noise-free, and starts
  // afresh at a new sender. kObserver: a detector's link on a vehicle whose law sends none
  // (<detector type="crosscheck" rate latency beaconNoise>): every vehicle ahead sends a CAM,
  // and the link keeps what is in flight across a change of sender.
  enum class Kind { kLaw, kObserver };
  Kind kind = Kind::kLaw;
  LinkTopology topology = LinkTopology::kPredecessor;
  double rate_hz = 10.0;    // [Hz]
  double latency_s = 0.0;   // [s]
  double noise_mps = 0.0;   // Gaussian noise on the speed [m/s]
  double loss = 0.0;        // probability a beacon is lost
  double timeout_s = 1.0;   // kLaw: the law uses the newest beacon while at most this old [s]
  std::uint64_t key = 0;    // seeds the link's noise and loss
  // A message attack on this link (delay, jam, replay: docs/extending.md): wraps the radio
  // each time the link (re)starts; empty: the radio alone.
  std::function<std::unique_ptr<LinkStage>(std::unique_ptr<LinkStage> radio)> decorate;
};

// What a link delivered to its receiver at one step.
struct ReceivedBeacons {
  // The beacons that arrived at this step, in send order: after the V2V value attack of the
  // receiver (ApplyValueAttack) on a kLaw link, i.e. what the vehicle received. The crosscheck
  // detector and the fusion fallback read these.
  std::vector<Beacon> arrived;
  double latency_s = 0.0;  // the link's
  double noise_mps = 0.0;  // the link's beacon noise (the fusion's sigma)
  // The receiver's own front bumper at this step, in the beacons' frame (Beacon::pos) [m]: a
  // reader compares a beacon's position with it (and with its radar's range and spacing).
  PlanePoint receiver_pos;
};

// What the receiver's engine state says of one sender at one step: the vehicle ahead (its
// sender under LinkTopology::kPredecessor) or its platoon leader (kPlatoonLeader).
struct Heard {
  int sender = -1;            // its slot (-1: none in range, or not one of the run's)
  bool in_range = false;      // the vehicle ahead is in the receiver's range (observer links)
  bool cooperative = false;   // it is present, valid and sends beacons (a law link hears it)
  double speed_mps = 0.0;     // its speed (of the vehicle ahead: as the engine reports the
                              // receiver's leader) [m/s]
  double accel_mps2 = 0.0;    // its realised acceleration (0 at its first sample) [m/s^2]
  PlanePoint pos;             // its front bumper (engine/engine.h, VehicleState::x) [m]
  double own_speed_mps = 0.0;  // the receiver's speed [m/s]
  PlanePoint own_pos;          // the receiver's front bumper [m]
};

// The V2V channel: every link of the run (sender slot -> receiver slot) and, each step, each
// receiver's received beacons. A receiver's links are declared at its departure: its law's
// (link 0 when the law reads beacons) and the observer links its detectors ask for. The law
// reads LawInput (its newest beacon), every detector and the fusion fallback read Received:
// the same beacons.
class V2vChannel {
 public:
  // A receiver departs: its old links (of a vehicle that had the slot before) are dropped.
  void Open(int receiver);
  // Declares a link to `receiver`; returns its index in Received(receiver).
  int AddLink(int receiver, LinkSpec spec);
  // Its cooperative law's link of `topology`, declared at most once per topology and departure,
  // the predecessor's first (link 0 then); `decorate`: a message attack on it (LinkSpec::decorate).
  int AddLawLink(int receiver, const V2vLinkParams& p, std::uint64_t key,
                 decltype(LinkSpec::decorate) decorate = {},
                 LinkTopology topology = LinkTopology::kPredecessor);
  int law_link(int receiver) const;  // its predecessor law link; -1: the law reads no beacons
  bool Listens(int receiver) const;  // it has a link
  const LinkSpec& Spec(int receiver, int link) const;

  // The sender's slot for this step (-1: none) of the receiver's law links of `topology`, from
  // the engine's slot of that sender (the receiver's leader; its platoon leader) and the
  // sender's identity (the session's departure number, which tells the occupants of a recycled
  // slot apart; none: no such sender). A new identity restarts the kLaw links of `topology`.
  int SenderSlot(int receiver, std::optional<int> sender_slot,
                 std::optional<std::uint64_t> sender_identity,
                 LinkTopology topology = LinkTopology::kPredecessor) {
    Source& src = receivers_[static_cast<size_t>(receiver)].sources[Index(topology)];
    if (src.epoch == 0 || sender_identity != src.identity) {
      src.identity = sender_identity;
      src.sender = sender_identity ? sender_slot.value_or(-1) : -1;
      ++src.epoch;
    }
    return src.sender;
  }
  // Whether the receiver's law has a link of `topology` (AddLawLink).
  bool HasLawLink(int receiver, LinkTopology topology) const;

  // One step k at time t [s] of every link of `receiver`: its predecessor as `ahead` says, its
  // platoon leader as `head` says (read by its kPlatoonLeader law link only; null: none).
  void Step(int receiver, long k, double t, double dt, const Heard& ahead,
            const Heard* head = nullptr);
  // The receiver's V2V value attack (leaderSpeed / leaderAccel, active at `clock`) on the
  // beacons that arrived on its law's predecessor link at this step (not its platoon leader's) (a non-finite result keeps the true
  // value, as the vehicle pipeline does for the law's beacon).
  void ApplyValueAttack(int receiver, const SensorAttack& attack, const AttackClock& clock);

  // What each link of `receiver` delivered at its last Step (index: AddLink's).
  const std::vector<ReceivedBeacons>& Received(int receiver) const {
    return receivers_[static_cast<size_t>(receiver)].received;
  }
  // What its law is fed from `topology`'s sender before the attack stage: the newest beacon of
  // the current sender while at most timeout_s old (received = false without a link of that
  // topology). vehicle_pipeline's Perceive falsifies the predecessor's, also between samples.
  const V2vInput& LawInput(int receiver, LinkTopology topology = LinkTopology::kPredecessor) const {
    return receivers_[static_cast<size_t>(receiver)].sources[Index(topology)].law_in;
  }

 private:
  struct Link {
    LinkSpec spec;
    std::unique_ptr<LinkStage> stage;  // null: a kLaw link waiting for its first sender
    long epoch = 0;                    // the sender epoch it was started for
    std::optional<Beacon> newest;      // kLaw: the newest beacon of the current sender
  };
  // One sender the receiver's law links hear (per LinkTopology): its identity and slot, the
  // epoch (a new identity starts a new one: the law's link of that topology restarts), and
  // what the law is fed from it.
  struct Source {
    std::optional<std::uint64_t> identity;
    int sender = -1;
    long epoch = 0;
    V2vInput law_in;
  };
  struct Receiver {
    std::vector<Link> links;
    std::vector<ReceivedBeacons> received;
    int law = -1;  // the predecessor law link
    Source sources[2];  // by Index(LinkTopology)
  };
  static size_t Index(LinkTopology t) { return t == LinkTopology::kPredecessor ? 0u : 1u; }
  void StepLink(Receiver& r, size_t i, long k, double t, double dt, const Heard& heard);
  static std::unique_ptr<LinkStage> Start(const LinkSpec& spec);
  std::vector<Receiver> receivers_;
};

}  // namespace accattack
