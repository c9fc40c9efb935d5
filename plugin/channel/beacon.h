#pragma once

#include <cstdint>
#include <deque>
#include <vector>

namespace accattack {

// A point in the network's Cartesian frame [m]: SUMO's x, y (getPosition), which the ODE
// engine reproduces on its lane's shape (engine/engine.h, VehicleState::x).
struct PlanePoint {
  double x = 0.0;
  double y = 0.0;
};

// One V2X beacon (a CAM-like message) of a sender as its receiver gets it: the sender's speed
// at the send step (plus the link's noise), its acceleration and its position, stamped with
// the send step.
struct Beacon {
  long sent_k = 0;                // step index at which the sender sent it
  double sent_s = 0.0;            // send time [s]
  double leader_speed_mps = 0.0;  // payload: the sender's speed + the link's noise [m/s]
  double leader_accel_mps2 = 0.0;  // payload: the sender's realised acceleration [m/s^2]
  PlanePoint pos;                 // payload: the sender's front bumper at the send step [m]
};

// One stage of a link: what the sender puts on the air at step k goes in, what reaches the
// receiver at k comes out. BeaconLink is the radio; a message attack (delay, jam, replay) is a
// stage that wraps another (channel/v2v_channel.h owns every stage).
class LinkStage {
 public:
  virtual ~LinkStage() = default;
  // One step k at time t [s] (step dt [s]): `sends` whether the sender is on the air, its
  // speed, acceleration and position; `key` seeds the link's noise and loss. Returns the
  // beacons received at this step, in send order (valid until the next call).
  virtual const std::vector<Beacon>& Update(long k, double t, double dt, bool sends,
                                            double speed_mps, std::uint64_t key,
                                            double accel_mps2, PlanePoint pos) = 0;
};

// The radio of one link (sender -> receiver): the sender sends its speed plus Gaussian noise
// (and its acceleration and position, noise-free) every 1/rate_hz s (at the first step at or after its time); the
// receiver gets it latency_s later unless it is lost (probability loss, drawn per beacon from
// the link's key). Used only by the V2V channel (channel/v2v_channel.h); every reader of
// beacons (a cooperative law, the crosscheck detector, the fusion fallback) reads the channel.
class BeaconLink final : public LinkStage {
 public:
  BeaconLink(double rate_hz, double latency_s, double noise_mps, double loss = 0.0)
      : rate_hz_(rate_hz), latency_s_(latency_s), noise_mps_(noise_mps), loss_(loss) {}

  const std::vector<Beacon>& Update(long k, double t, double dt, bool sends, double speed_mps,
                                    std::uint64_t key, double accel_mps2 = 0.0,
                                    PlanePoint pos = {}) override;
  const std::vector<Beacon>& received() const { return received_; }
  double latency_s() const { return latency_s_; }

 private:
  double rate_hz_, latency_s_, noise_mps_, loss_;
  double next_send_ = -1e300;
  std::deque<Beacon> in_flight_;
  std::vector<Beacon> received_;
};

}  // namespace accattack
