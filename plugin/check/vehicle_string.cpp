#include "check/vehicle_string.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "io/sumo_scenario.h"
#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

namespace {

std::optional<double> ParseNumber(const std::map<std::string, std::string>& attrs,
                                  const std::string& key) {
  const auto it = attrs.find(key);
  if (it == attrs.end()) return std::nullopt;
  double value = 0.0;
  const std::string& s = it->second;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// Speed limit of the lane a vehicle departs on (lane `departLane` if numeric, else lane 0).
std::optional<double> LaneSpeed(const XmlFile& net, const std::string& edge,
                                const std::string& depart_lane) {
  const pugi::xml_node root = net.DocumentElement();
  for (const pugi::xml_node& e : root.children("edge")) {
    if (edge != e.attribute("id").value()) continue;
    long index = 0;
    if (!depart_lane.empty()) {
      const auto [ptr, ec] =
          std::from_chars(depart_lane.data(), depart_lane.data() + depart_lane.size(), index);
      if (ec != std::errc() || ptr != depart_lane.data() + depart_lane.size()) index = 0;
    }
    for (const pugi::xml_node& lane : e.children("lane")) {
      if (lane.attribute("index").as_llong(-1) == index) {
        const double v = lane.attribute("speed").as_double(-1.0);
        if (v > 0.0) return v;
      }
    }
  }
  return std::nullopt;
}

// SUMO 1.15 defaults of a passenger vType (sumo.dlr.de/docs/Definition_of_Vehicles...).
constexpr double kSumoDefaultAccel = 2.6;
constexpr double kSumoDefaultDecel = 4.5;
constexpr double kSumoDefaultTau = 1.0;
constexpr double kSumoDefaultMinGap = 2.5;
constexpr double kSumoDefaultMaxSpeed = 55.55;
constexpr double kSumoDefaultDelta = 4.0;

// The scenario's vehicles in string order (departPos descending), or an empty list and
// *problem when the order cannot be inferred.
std::vector<const SumoVehicle*> StringOrder(const SumoScenario& sc, std::string* problem) {
  struct Entry {
    const SumoVehicle* vehicle;
    double pos;
  };
  std::vector<Entry> entries;
  const SumoVehicle& first = sc.vehicles.front();
  const auto depart_of = [](const SumoVehicle& v) {
    const auto it = v.attributes.find("depart");
    return it == v.attributes.end() ? std::string() : it->second;
  };
  for (const SumoVehicle& v : sc.vehicles) {
    const auto pos = ParseNumber(v.attributes, "departPos");
    if (!pos) {
      *problem = v.where + ": vehicle '" + v.id +
                 "' has no numeric departPos: the string order cannot be inferred";
      return {};
    }
    if (depart_of(v) != depart_of(first) || v.route_edges.empty() || first.route_edges.empty() ||
        v.route_edges.front() != first.route_edges.front()) {
      *problem = v.where + ": vehicle '" + v.id + "' departs at another time or on another " +
                 "edge than '" + first.id + "': the string order cannot be inferred";
      return {};
    }
    entries.push_back({&v, *pos});
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.pos > b.pos; });
  std::vector<const SumoVehicle*> ordered;
  ordered.reserve(entries.size());
  for (const Entry& e : entries) ordered.push_back(e.vehicle);
  return ordered;
}

// A vehicle driven by an experiment <controller>.
void DescribeAcc(const Experiment& exp, const SumoVehicle& v, const AccController* ctl,
                 StringVehicle& sv) {
  sv.kind = StringVehicle::Kind::kAcc;
  sv.controller = ctl;
  for (const auto& a : exp.acc) {
    if (std::find(a.vehicles.begin(), a.vehicles.end(), v.id) != a.vehicles.end()) {
      sv.controller_id = a.controller;
    }
  }
  sv.source = "controller '" + sv.controller_id + "' (" + ctl->law().Name() + ")";
}

// A vehicle left to SUMO with an IDM vType: its parameters, SUMO's defaults where unset, v0 from
// maxSpeed and the departure lane's speed (the network is loaded on first use into `net`).
void DescribeSumoIdm(const SumoScenario& sc, const SumoVehicle& v, const SumoVType& type,
                     std::optional<XmlFile>& net, StringVehicle& sv) {
  const auto& at = type.attributes;
  sv.kind = StringVehicle::Kind::kSumoIdm;
  sv.source = "vType '" + v.type + "' (" + type.where + ")";
  std::vector<std::string> defaults;
  const auto get = [&](const char* key, double fallback) {
    if (const auto x = ParseNumber(at, key)) return *x;
    defaults.push_back(key);
    return fallback;
  };
  sv.idm.s0 = get("minGap", kSumoDefaultMinGap);
  sv.idm.T = get("tau", kSumoDefaultTau);
  sv.idm.a = get("accel", kSumoDefaultAccel);
  sv.idm.b = get("decel", kSumoDefaultDecel);
  sv.idm.delta = get("delta", kSumoDefaultDelta);
  const double max_speed = get("maxSpeed", kSumoDefaultMaxSpeed);
  const double speed_factor = ParseNumber(at, "speedFactor").value_or(1.0);
  if (!net) net.emplace(XmlFile::Load(sc.net_file));
  const auto lane_it = v.attributes.find("departLane");
  const auto lane = LaneSpeed(*net, v.route_edges.front(),
                              lane_it == v.attributes.end() ? "" : lane_it->second);
  sv.idm.v0 = lane ? std::min(max_speed, *lane * speed_factor) : max_speed;
  if (!lane) sv.note = "lane speed not found in the network: v0 = maxSpeed";
  const auto dev = ParseNumber(at, "speedDev");
  if (!dev || *dev != 0.0) {
    sv.note += std::string(sv.note.empty() ? "" : "; ") +
               "speedDev is not 0: SUMO draws v0 at random, the mean is used";
  }
  if (!defaults.empty()) {
    std::string list;
    for (const auto& d : defaults) list += (list.empty() ? "" : ", ") + d;
    sv.note += std::string(sv.note.empty() ? "" : "; ") + "SUMO defaults for " + list;
  }
  try {
    sv.idm.Validate();
  } catch (const InvalidInput& err) {
    sv.kind = StringVehicle::Kind::kUnsupported;
    sv.note = type.where + ": " + err.what();
  }
}

// A vehicle left to SUMO: IDM if its vType says so, otherwise unsupported.
void DescribeSumoVehicle(const SumoScenario& sc, const SumoVehicle& v,
                         std::optional<XmlFile>& net, StringVehicle& sv) {
  const auto t = sc.vtypes.find(v.type);
  if (t == sc.vtypes.end()) {
    sv.kind = StringVehicle::Kind::kUnsupported;
    sv.note = "vType '" + v.type + "' is SUMO's default (Krauss): only IDM can be linearised";
    return;
  }
  const auto& at = t->second.attributes;
  const auto model = at.find("carFollowModel");
  if (model == at.end() || model->second != "IDM") {
    sv.kind = StringVehicle::Kind::kUnsupported;
    sv.note = t->second.where + ": vType '" + v.type + "' uses carFollowModel '" +
              (model == at.end() ? std::string("Krauss") : model->second) +
              "': only IDM can be linearised";
    return;
  }
  DescribeSumoIdm(sc, v, t->second, net, sv);
}

}  // namespace

VehicleString ReadVehicleString(const Experiment& exp) {
  VehicleString out;
  const SumoScenario sc = LoadSumoScenario(exp.sumo_config);
  if (!sc.flow_ids.empty()) {
    out.problem = "the scenario has <flow> elements: the string order cannot be inferred";
    return out;
  }
  if (sc.vehicles.empty()) {
    out.problem = "the scenario defines no vehicles";
    return out;
  }
  const std::vector<const SumoVehicle*> ordered = StringOrder(sc, &out.problem);
  if (!out.problem.empty()) return out;

  std::optional<XmlFile> net;
  for (const SumoVehicle* vehicle : ordered) {
    const SumoVehicle& v = *vehicle;
    StringVehicle sv;
    sv.id = v.id;
    if (exp.ProfileFor(v.id) != nullptr) {
      sv.kind = StringVehicle::Kind::kProfile;
      sv.source = "profile (" + exp.ProfileFor(v.id)->where + ")";
    } else if (const AccController* ctl = exp.ControllerFor(v.id)) {
      DescribeAcc(exp, v, ctl, sv);
    } else {
      DescribeSumoVehicle(sc, v, net, sv);
    }
    out.vehicles.push_back(std::move(sv));
  }
  return out;
}

}  // namespace accattack
