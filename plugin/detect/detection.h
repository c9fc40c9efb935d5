#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "detect/detector.h"

namespace accattack {

// One ACC vehicle's detectors (one instance of each of the run's), held by its slot.
struct DetectorBank {
  std::vector<std::unique_ptr<Detector>> detectors;
  std::vector<std::uint8_t> alarm;
  std::vector<std::uint64_t> keys;  // per detector: its observer link's key
  std::vector<int> link;  // per detector: the channel link it reads (Received index), -1: none
  std::vector<char> alarmed_ever;
  bool attack_started = false;
};

// The detectors of an experiment on every ACC vehicle of a run: one instance of each per
// vehicle, fed the vehicle's samples in time order; the per-detector results of summary.json.
class DetectionMonitor {
 public:
  // `noise_seed`: the <noise> seed, which also seeds the crosscheck observer links' noise.
  DetectionMonitor(std::vector<DetectorSpec> specs, long noise_seed);

  const std::vector<DetectorSpec>& specs() const { return specs_; }

  // A fresh bank for ACC vehicle `vehicle` (its observer links' noise is seeded by the id).
  // With a channel, each crosscheck or plausibility detector reads `receiver`'s beacons there:
  // its law's link when it has one (declare it first), else an observer link it declares now.
  DetectorBank NewBank(const std::string& vehicle, V2vChannel* channel = nullptr,
                       int receiver = -1) const;
  // One sample of the vehicle whose bank it is (in.k, in.t, ...; in.beacons is set
  // here, from `received`: the receiver's V2vChannel::Received of this step, or null). Returns
  // one flag per detector (1: alarm), valid until the next call.
  const std::vector<std::uint8_t>& Update(DetectorBank& bank, DetectorInput in,
                                          const std::vector<ReceivedBeacons>* received = nullptr);
  // The same for callers without slots (tests): the bank is found by vehicle id.
  const std::vector<std::uint8_t>& Update(const std::string& vehicle, DetectorInput in);

  // summary.json "detection": {ID: {type, threshold, alarms, first_alarm_s, delay_s,
  // false_alarms, vehicles_alarmed, max_statistic, max_statistic_attacked}}; a plausibility
  // detector adds checks_failed and checks_failed_attacked: {check: failures} over the samples
  // at which the vehicle's attack was off / on.
  nlohmann::ordered_json ToJson() const;

 private:
  struct Tally {
    long alarms = 0;        // alarm onsets, over all vehicles
    long false_alarms = 0;  // onsets on a vehicle whose attack was not active at that step
    long vehicles_alarmed = 0;
    double first_alarm_s = NAN;
    double first_alarm_after_attack_s = NAN;  // first onset at or after the first attack start
    double max_statistic = NAN;           // over samples before the vehicle's attack started
    double max_statistic_attacked = NAN;  // over attacked vehicles' samples from their attack on
    // plausibility: failed checks at samples whose vehicle's attack was off / on.
    CheckFailures checks_attack_free{}, checks_attacked{};
  };
  std::vector<DetectorSpec> specs_;
  long noise_seed_;
  std::unordered_map<std::string, DetectorBank> by_id_;  // Update(vehicle, in) only
  std::vector<Tally> tallies_;
  double first_attack_s_ = NAN;
};

}  // namespace accattack
