#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "attack/message_attack.h"
#include "channel/beacon.h"

namespace accattack {

// Whether the receiver's message attack is on at this step, and the time since its onset [s]:
// set by the vehicle's attack stage before its links step (session/acc_stage.cpp), read by
// every MessageStage of its links.
struct MessageSwitch {
  bool on = false;
  double since_onset_s = 0.0;
  PlanePoint receiver_pos;  // the receiver's front bumper at this step (ghost: its direction)
};

// A message attack as a stage of a law link (LinkSpec::decorate): it wraps the link's radio and
// changes what reaches the receiver while `on` says the attack is on. Off, and with nothing held
// back, it passes the radio's beacons through unchanged.
//   delay: a beacon the radio delivered at time a reaches the receiver at the first step t with
//          t - a >= D(t), D = messageDelay + messageDelayRate tau (its stamps unchanged: its
//          age grows by D); at the switch-off what is held back arrives at once.
//   jam:   each beacon the radio delivered is lost with probability messageLoss (1: every one),
//          drawn per beacon from the link's key and its send step.
//   (the payload: speed, acceleration and position; the stamps: sent_k, sent_s)
//   freeze: each beacon the radio delivers carries the payload of the last one it delivered
//          before the onset (none: the first after it), with its own stamps (as if fresh).
//   replay: each beacon the radio delivers carries the payload of the newest one sent at
//          least messageDelay earlier (none recorded yet: its own), with its own stamps.
//   eventualStop: each beacon the radio delivers claims speed 0, acceleration 0 and the
//          position of the last one it delivered before the onset (none: the first after it).
//   constSpeed / constSpeedOffset: speed = value / speed + value; randomSpeed /
//          randomSpeedOffset: speed uniform in [0, range] / speed + uniform in [-range, range],
//          drawn per beacon from the link's key and its send step; a speed below 0 is sent as
//          0. The acceleration and position are the radio's.
//   constPos / constPosOffset / randomPos / randomPosOffset: the position's counterparts (x
//          and y each, ranges range and range_y); speed and acceleration are the radio's.
//   ghost: anchored at the last beacon delivered before the onset (none: the first after it),
//          sent at s0 with speed v0 and position p0, and the receiver's position r0 at the
//          onset: each beacon the radio delivers, sent at s, is followed (add) or replaced
//          (replace) by the ghost's, with its stamps: speed v(tau) = max(0, v0 - d tau),
//          acceleration -d while v > 0 (else 0), position p0 + u (gap + x(tau)), tau = s - s0,
//          x(tau) the distance driven at v, u the unit vector from r0 to p0 ((1, 0) if they
//          coincide), d = ghost_decel, gap = ghost_gap_m.
class MessageStage final : public LinkStage {
 public:
  MessageStage(std::unique_ptr<LinkStage> radio, const MessageAttack& attack,
               std::shared_ptr<const MessageSwitch> on)
      : radio_(std::move(radio)), attack_(attack), on_(std::move(on)) {}

  const std::vector<Beacon>& Update(long k, double t, double dt, bool sends, double speed_mps,
                                    std::uint64_t key, double accel_mps2, PlanePoint pos) override;

 private:
  struct Held {
    Beacon beacon;
    double arrived_s;  // when the radio delivered it [s]
  };
  void Delay(const std::vector<Beacon>& radio, double t);
  void Jam(const std::vector<Beacon>& radio, std::uint64_t key);
  // Off: the radio's beacons pass unchanged and the last one is kept (freeze's, eventualStop's
  // and the ghost's anchor); returns whether it was off.
  bool PassedWhileOff(const std::vector<Beacon>& radio);
  void Freeze(const std::vector<Beacon>& radio);
  void Replay(const std::vector<Beacon>& radio);
  // The payload kinds that rewrite each beacon while on (eventualStop, the falsifications).
  void Rewrite(const std::vector<Beacon>& radio, std::uint64_t key);
  Beacon Falsified(const Beacon& b, std::uint64_t key) const;
  void Ghost(const std::vector<Beacon>& radio);
  Beacon GhostBeacon(const Beacon& b) const;
  // freeze, eventualStop, ghost: the beacon the attack anchors at while on (last_ before it).
  const Beacon& Anchor(const std::vector<Beacon>& radio);
  // `b` with the payload of `source` (its speed, acceleration and position), b's stamps.
  static Beacon Resent(const Beacon& b, const Beacon& source);

  std::unique_ptr<LinkStage> radio_;
  MessageAttack attack_;
  std::shared_ptr<const MessageSwitch> on_;
  std::deque<Held> held_;        // delay: what the radio delivered, not yet passed on
  std::optional<Beacon> last_;   // freeze, eventualStop, ghost: the last beacon delivered while off
  std::optional<Beacon> frozen_;  // their anchor while on
  std::deque<Beacon> history_;    // replay: the recording (the radio's beacons)
  PlanePoint ghost_dir_;          // ghost: u, set with frozen_
  std::vector<Beacon> out_;
};

}  // namespace accattack
