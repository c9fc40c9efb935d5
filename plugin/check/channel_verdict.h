#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detect/detector.h"

namespace accattack {

class SensorAttack;
struct Experiment;

// Attacker capabilities as data (issue 33): which of the victim's channels an attack touches,
// derived from the attack. radar: the spacing and relative speed its radar reports (spacing,
// relativeSpeed, the consistent pair); beacon: the beacons it receives from its predecessor
// (leaderSpeed, leaderAccel, their "consistent" forms, message=). The victim's own speed
// (odometry) is trusted by every detector and no attack touches it yet.
struct AttackChannels {
  bool radar_spacing = false;
  bool radar_relative_speed = false;
  bool beacon_values = false;   // leaderSpeed/leaderAccel functions (g3, g4)
  bool beacon_story = false;    // leaderSpeed="consistent" (the radar's story on the beacon)
  bool beacon_messages = false;  // message= (delay, jam, freeze, replay)
  bool radar() const { return radar_spacing || radar_relative_speed; }
  bool beacon() const { return beacon_values || beacon_story || beacon_messages; }
  // "radar", "beacon", "radar+beacon" or "none".
  std::string Text() const;
};
AttackChannels ChannelsOf(const SensorAttack& attack);

// What an attack must control to leave one detector's residual at zero, and the condition.
struct DetectorRequirement {
  std::string detector;   // its id
  std::string type;       // consistency, kalman, rdc, crosscheck
  std::string channels;   // the channels its residual reads: "radar", "radar+beacon", ...
  std::string condition;  // in words
};
DetectorRequirement RequirementOf(const DetectorSpec& d);

// One attack against one detector.
struct ChannelVerdict {
  DetectorRequirement requirement;
  // "visible", "not visible" or "depends" (the condition involves the run's trajectory and is
  // not decided from the attack alone: a run measures it).
  std::string verdict;
  std::string reason;
};

// The verdicts of `attack` against each detector of the experiment, on a vehicle whose law
// reads beacons or not (a crosscheck reads that law's beacons, else its observer link, which
// leaderSpeed/leaderAccel functions do not reach: docs/check.md, "Channel verdicts"), with
// the stealth verdict (in C or D) for the white-box rdc detector; a switch-off at or after
// `run_end_s` (the run's end) is not reached.
struct ChannelReport {
  std::string channels;  // AttackChannels::Text
  std::vector<ChannelVerdict> verdicts;
  std::vector<std::string> notes;
};
ChannelReport ChannelVerdicts(const SensorAttack& attack, const std::vector<DetectorSpec>& detectors,
                              bool law_reads_beacons, bool in_set,
                              double run_end_s = std::numeric_limits<double>::infinity());

// The same against the detectors of `exp`; none without an experiment or detectors.
std::optional<ChannelReport> ChannelVerdictsIn(const Experiment* exp, const SensorAttack& attack,
                                               bool law_reads_beacons, bool in_set);

nlohmann::ordered_json ChannelReportJson(const ChannelReport& r);
// "  channels: radar+beacon\n  crosscheck (crosscheck, radar+beacon): not visible: ...\n".
std::string ChannelReportText(const ChannelReport& r);

}  // namespace accattack
