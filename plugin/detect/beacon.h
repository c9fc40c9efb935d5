#pragma once

#include <cstdint>
#include <deque>
#include <vector>

namespace accattack {

// One V2X beacon (a CAM-like message) of the leader as its follower receives it: the leader's
// speed at the send step, plus the channel's noise, stamped with the send step.
struct Beacon {
  long sent_k = 0;                // step index at which the leader sent it
  double sent_s = 0.0;            // send time [s]
  double leader_speed_mps = 0.0;  // payload: the leader's true speed + noise [m/s]
  double leader_accel_mps2 = 0.0;  // payload: the leader's realised acceleration [m/s^2]
};

// The beacon model of the crosscheck detector (detect/detector.h, CrosscheckParams): the
// leader sends its true speed plus Gaussian noise (and its acceleration) every 1/rate_hz s (at
// the first step at or after its time), and the follower receives it latency_s later unless
// it is lost (probability loss, drawn per beacon from the link's key). The one place this
// maths lives: the crosscheck detector compares what it receives with the radar, the fusion
// fallback (pipeline/fallback.h) dead-reckons the spacing with it, and cooperative laws (CACC)
// drive on it (the run session's V2V stage).
class BeaconLink {
 public:
  BeaconLink(double rate_hz, double latency_s, double noise_mps, double loss = 0.0)
      : rate_hz_(rate_hz), latency_s_(latency_s), noise_mps_(noise_mps), loss_(loss) {}

  // One step k at time t [s] (step dt [s]): sends a beacon when one is due and the leader is
  // known (its true speed `leader_speed_true` [m/s]; `key` seeds the noise of this vehicle's
  // link), and delivers those whose latency has passed. Returns the beacons received at this
  // step, in send order (valid until the next call).
  const std::vector<Beacon>& Update(long k, double t, double dt, bool leader_known,
                                    double leader_speed_true, std::uint64_t key,
                                    double leader_accel_true = 0.0);
  const std::vector<Beacon>& received() const { return received_; }
  double latency_s() const { return latency_s_; }

 private:
  double rate_hz_, latency_s_, noise_mps_, loss_;
  double next_send_ = -1e300;
  std::deque<Beacon> in_flight_;
  std::vector<Beacon> received_;
};

}  // namespace accattack
