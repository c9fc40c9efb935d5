#include "check/channel_verdict.h"

#include <cmath>
#include <limits>

#include "attack/sensor_attack.h"
#include "io/experiment.h"
#include "util/error.h"

namespace accattack {

std::string AttackChannels::Text() const {
  if (radar() && beacon()) return "radar+beacon";
  if (radar()) return "radar";
  if (beacon()) return "beacon";
  return "none";
}

AttackChannels ChannelsOf(const SensorAttack& a) {
  AttackChannels c;
  c.radar_spacing = a.g1().has_value();
  c.radar_relative_speed = a.g2().has_value() || a.consistent();
  c.beacon_values = a.FalsifiesV2v();
  c.beacon_story = a.FollowsRadarOnBeacon();
  c.beacon_messages = a.message().has_value();
  return c;
}

DetectorRequirement RequirementOf(const DetectorSpec& d) {
  DetectorRequirement r;
  r.detector = d.id;
  r.type = ToString(d.type);
  switch (d.type) {
    case DetectorType::kConsistency:
      r.channels = "radar";
      r.condition = "the perceived relative speed is the perceived spacing's derivative, "
                    "d(perceived s)/dt = perceived dv";
      break;
    case DetectorType::kKalman:
      r.channels = "radar";
      r.condition = "d(perceived s)/dt = perceived dv, and the perceived leader speed v + perceived dv "
                    "accelerates within the model's accelNoise = " +
                    FormatNumber(d.kalman.accel_noise_mps2) + " m/s^2 (no jump)";
      break;
    case DetectorType::kRdc:
      r.channels = "none (white-box: it reads the attack and the truth)";
      r.condition = "every attacked sample meets the stealth conditions (set C or D)";
      break;
    case DetectorType::kCrosscheck:
      r.channels = "radar+beacon";
      r.condition = "the received leader speed follows v + the perceived relative speed: each beacon "
                    "carries the radar's relative-speed injection of its send time";
      break;
    case DetectorType::kPlausibility:
      r.channels = "beacon (radar for its range check)";
      r.condition = "every beacon is plausible: its interval and age, its speed and acceleration, its "
                    "speed change against the reported accelerations, its position against the previous "
                    "beacon's and the speeds, and against own position + perceived spacing + length "
                    "(rangeTolerance " + FormatNumber(d.plausibility.range_tol_m) + " m)";
      break;
  }
  return r;
}

namespace {

// The injection starts without a jump: a ramp-in, a weight starting at 0, or g1 = 0 at tau = 0.
bool OnsetContinuous(const SensorAttack& a) {
  const TimeProfile& p = a.profile();
  if (p.ramp_in_s > 0.0) return true;
  if (!p.weight.empty() && !p.weight.front().y().empty() && p.weight.front().y().front() == 0.0) return true;
  if (!a.g1() || a.type() != AttackType::kAdditive) return false;
  for (const double s : {1.0, 5.0, 20.0, 50.0, 100.0, 250.0}) {
    if (std::abs(a.g1()->At({s, 0.0, 20.0, 0.0})) > 1e-12) return false;
  }
  return true;
}

// The switch-off is a jump of the perceived spacing: a window end before the run's without rampOut.
bool OffsetJumps(const SensorAttack& a, double run_end_s) {
  return a.g1().has_value() && a.window().end < run_end_s && a.profile().ramp_out_s == 0.0;
}

ChannelVerdict Consistency(const SensorAttack& a, const AttackChannels& ch, const DetectorRequirement& req,
                           double run_end_s) {
  ChannelVerdict v{req, "not visible", ""};
  if (!ch.radar()) {
    v.reason = "the attack touches no radar reading";
    return v;
  }
  if (!OnsetContinuous(a) && ch.radar_spacing) {
    return {req, "visible", "its switch-on is a jump of the perceived spacing (no rampIn; g1 is not 0 at tau = 0)"};
  }
  if (a.consistent()) {
    v.reason = "the consistent pair: perceived dv = d(perceived s)/dt";
    if (OffsetJumps(a, run_end_s)) {
      v.verdict = "depends";
      v.reason += "; its switch-off at end = " + FormatNumber(a.window().end) +
                  " s is a jump of the perceived spacing (no rampOut): visible if the run reaches it";
    }
    return v;
  }
  if (!ch.radar_spacing) {
    return {req, "visible", "the perceived relative speed changes while the perceived spacing does not"};
  }
  if (!ch.radar_relative_speed) {
    return {req, "visible", "the perceived spacing changes while the perceived relative speed does not follow it"};
  }
  return {req, "depends", "g2 is not the consistent pair: perceived dv must equal d(perceived s)/dt along the run"};
}

ChannelVerdict Kalman(const SensorAttack& a, const AttackChannels& ch, const DetectorRequirement& req,
                      double run_end_s) {
  ChannelVerdict v = Consistency(a, ch, req, run_end_s);
  if (v.verdict != "not visible" || !ch.radar()) return v;
  v.verdict = "depends";
  v.reason += "; the perceived leader's extra acceleration (the injection's rate) must stay within "
              "the model's accelNoise along the run";
  return v;
}

ChannelVerdict Rdc(const SensorAttack& a, const AttackChannels& ch, const DetectorRequirement& req, bool in_set) {
  if (!ch.radar() && !a.FalsifiesV2v()) return {req, "not visible", "no value function to violate the stealth conditions"};
  if (in_set) return {req, "not visible", "in the set at every profile time (check's stealth verdict)"};
  return {req, "visible", "outside the set (check's stealth verdict)"};
}

ChannelVerdict Crosscheck(const SensorAttack& a, const AttackChannels& ch, const DetectorRequirement& req,
                          bool law_reads_beacons) {
  // leaderSpeed functions and message attacks reach the crosscheck's beacons on a law's link
  // only; the consistent story reaches every link that hears the predecessor.
  const bool g3_reaches = a.g3().has_value() && law_reads_beacons;
  const bool message_reaches = a.message().has_value() && law_reads_beacons;
  if (ch.radar_relative_speed && a.consistent_beacon_speed()) {
    return {req, "not visible", "consistent two-channel: each beacon carries the radar's relative-speed "
                                "injection of its send time, so the residual is the attack-free one"};
  }
  if (ch.radar_relative_speed && g3_reaches) {
    return {req, "depends", "radar and leaderSpeed = " + a.g3()->text() +
                                ": the beacon's offset must equal the radar's relative-speed injection at every send time"};
  }
  if (ch.radar_relative_speed) {
    return {req, "visible", "radar only: the relative-speed injection (perceived dv - sensed dv) enters the "
                            "residual, the beacons do not follow it"};
  }
  if (g3_reaches) {
    return {req, "visible", "beacon only: leaderSpeed = " + a.g3()->text() + " offsets the received speed, the radar does not follow"};
  }
  if (message_reaches) {
    using K = MessageAttack::Kind;
    const K k = a.message()->kind;
    if (k == K::kDelay) return {req, "not visible", "message delay: a beacon keeps its send time, the residual compares it there"};
    if (k == K::kJam) return {req, "not visible", "message jam: fewer beacons, no residual of its own (the CUSUM waits)"};
    return {req, "depends", std::string("message ") + ToString(k) +
                                ": old content arrives as fresh; visible once the leader's speed changes over its age"};
  }
  if (a.g3().has_value() || a.message().has_value()) {
    return {req, "not visible", "the law reads no beacons: leaderSpeed functions and message attacks reach none "
                                "of this vehicle's beacons (the crosscheck's observer link)"};
  }
  return {req, "not visible", "the attack touches neither the relative speed nor the beacons"};
}

// A run decides in most cases; the verdict names the check that sees it (docs/detection.md,
// "Beacon plausibility").
ChannelVerdict Plausibility(const SensorAttack& a, const AttackChannels& ch, const DetectorRequirement& req,
                            const PlausibilityParams& p) {
  if (a.message()) {
    using K = MessageAttack::Kind;
    const MessageAttack& m = *a.message();
    if (m.kind == K::kDelay && m.delay_s > p.max_age_s) {
      return {req, "visible", "message delay " + FormatNumber(m.delay_s) + " s > maxAge " +
                                  FormatNumber(p.max_age_s) + " s: the age check"};
    }
    if (m.kind == K::kJam && m.loss >= 1.0 && a.window().end - a.window().begin > p.max_interval_s) {
      return {req, "visible", "barrage jam longer than maxInterval " + FormatNumber(p.max_interval_s) +
                                  " s: a silence while the radar sees the leader (the frequency check)"};
    }
    return {req, "depends", std::string("message ") + ToString(m.kind) +
                                ": its content against the speeds, the previous beacon's position and the radar's "
                                "spacing; a run decides"};
  }
  if (ch.radar_spacing) {
    return {req, "depends", "a spacing injection beyond rangeTolerance " + FormatNumber(p.range_tol_m) +
                                " m puts the beacon's position off the radar's (the range check); a run decides"};
  }
  if (ch.beacon_values || ch.beacon_story) {
    return {req, "depends", "falsified beacon speed or acceleration: the speed-change and speed checks; a run decides"};
  }
  if (ch.radar()) return {req, "not visible", "a relative-speed injection alone: the checks read no relative speed"};
  return {req, "not visible", "the attack touches neither the radar nor the beacons"};
}

}  // namespace

ChannelReport ChannelVerdicts(const SensorAttack& attack, const std::vector<DetectorSpec>& detectors,
                              bool law_reads_beacons, bool in_set, double run_end_s) {
  ChannelReport r;
  const AttackChannels ch = ChannelsOf(attack);
  r.channels = ch.Text();
  for (const DetectorSpec& d : detectors) {
    const DetectorRequirement req = RequirementOf(d);
    switch (d.type) {
      case DetectorType::kConsistency:
        r.verdicts.push_back(Consistency(attack, ch, req, run_end_s));
        break;
      case DetectorType::kKalman:
        r.verdicts.push_back(Kalman(attack, ch, req, run_end_s));
        break;
      case DetectorType::kRdc:
        r.verdicts.push_back(Rdc(attack, ch, req, in_set));
        break;
      case DetectorType::kCrosscheck:
        r.verdicts.push_back(Crosscheck(attack, ch, req, law_reads_beacons));
        break;
      case DetectorType::kPlausibility:
        r.verdicts.push_back(Plausibility(attack, ch, req, d.plausibility));
        break;
    }
  }
  if (attack.FollowsRadarOnBeacon() && law_reads_beacons) {
    r.notes.push_back("the law's beacon follows the radar too (leaderSpeed/leaderAccel=\"consistent\"); the "
                      "stealth conditions above do not include that term");
  }
  return r;
}

std::optional<ChannelReport> ChannelVerdictsIn(const Experiment* exp, const SensorAttack& attack,
                                               bool law_reads_beacons, bool in_set) {
  if (exp == nullptr || exp->detectors.empty()) return std::nullopt;
  return ChannelVerdicts(attack, exp->detectors, law_reads_beacons, in_set, exp->end);
}

nlohmann::ordered_json ChannelReportJson(const ChannelReport& r) {
  nlohmann::ordered_json j;
  j["channels"] = r.channels;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ChannelVerdict& v : r.verdicts) {
    list.push_back({{"detector", v.requirement.detector},
                    {"type", v.requirement.type},
                    {"needs", v.requirement.channels},
                    {"condition", v.requirement.condition},
                    {"verdict", v.verdict},
                    {"reason", v.reason}});
  }
  j["detectors"] = list;
  j["notes"] = r.notes;
  return j;
}

std::string ChannelReportText(const ChannelReport& r) {
  std::string out = "  channels: " + r.channels + "\n";
  for (const ChannelVerdict& v : r.verdicts) {
    out += "  " + v.requirement.detector + " (" + v.requirement.type + ", needs " + v.requirement.channels +
           "): " + v.verdict + ": " + v.reason + "\n";
  }
  for (const std::string& n : r.notes) out += "  note: " + n + "\n";
  return out;
}

}  // namespace accattack
