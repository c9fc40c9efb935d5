#include "engine/ode/ode_scenario.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "io/sumo_scenario.h"
#include "io/xml_file.h"
#include "model/laws/idm_law.h"
#include "util/error.h"

namespace accattack {

const char* ToString(DriverKind kind) {
  switch (kind) {
    case DriverKind::kAcc:
      return "ACC";
    case DriverKind::kHuman:
      return "human (IDM)";
    case DriverKind::kProfile:
      return "speed profile";
  }
  return "?";
}

namespace {

constexpr const char* kOutside = "outside what the ODE engine models";

std::string Num(double x) { return FormatNumber(x); }

std::optional<double> ParseNumber(const std::string& text) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(*begin))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(end[-1]))) --end;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (begin == end || ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// ---------------------------------------------------------------------------------------------
// SUMO configuration: only options that cannot change the dynamics are accepted.

bool StartsWith(const std::string& s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

void CheckConfig(const std::filesystem::path& sumocfg) {
  const XmlFile cfg = XmlFile::Load(sumocfg);
  const pugi::xml_node root = cfg.DocumentElement();
  // Sections whose options are all harmless (outputs, logging, seeds of a deterministic run).
  const std::set<std::string> free_sections{"output", "report", "random_number", "gui_only"};
  // Options SUMO's engine sets itself or that cannot act in a single-lane string departing at 0.
  const std::map<std::string, std::set<std::string>> allowed{
      {"input", {"net-file", "route-files"}},
      {"time", {"begin", "end", "step-length"}},
      {"processing",
       {"collision.mingap-factor", "collision.action", "collision.check-junctions",
        "collision.stoptime", "time-to-teleport", "ignore-route-errors", "no-internal-links",
        "max-depart-delay", "threads"}},
  };
  for (const pugi::xml_node& section : root.children()) {
    if (section.type() != pugi::node_element) continue;
    const std::string name = section.name();
    if (free_sections.count(name)) continue;
    const auto it = allowed.find(name);
    if (it == allowed.end()) {
      throw InvalidInput(cfg.Where(section) + ": SUMO config section <" + name + "> is " +
                         kOutside +
                         " (accepted: input, time, processing, output, report, "
                         "random_number, gui_only)");
    }
    for (const pugi::xml_node& option : section.children()) {
      if (option.type() != pugi::node_element) continue;
      const std::string opt = option.name();
      if (it->second.count(opt)) continue;
      std::string why;
      if (opt == "additional-files") {
        why =
            ": additional files (stops, detectors, calibrators, variable speed signs, ...) "
            "are not read by the ODE engine";
      } else if (StartsWith(opt, "step-method")) {
        why =
            ": the ODE engine's euler integrator reproduces SUMO's default semi-implicit "
            "Euler update only";
      } else {
        why = ": it may change what SUMO computes, and the ODE engine does not model it";
      }
      throw InvalidInput(cfg.Where(option) + ": SUMO option <" + opt + "> is " + kOutside + why);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Net file: the one edge the string drives on.

struct Lane {
  std::string edge;
  std::string id;
  double length = 0.0;
  double speed = 0.0;
  std::vector<std::array<double, 2>> shape;
};

// A lane's shape="x,y x,y ...": at least two points (SUMO writes one for every lane).
std::vector<std::array<double, 2>> ReadShape(const XmlFile& net, const pugi::xml_node& lane) {
  std::vector<std::array<double, 2>> out;
  const std::string text = lane.attribute("shape").value();
  size_t at = 0;
  bool ok = true;
  while (ok && at < text.size()) {
    const size_t end = std::min(text.find(' ', at), text.size());
    const std::string point = text.substr(at, end - at);
    at = end + 1;
    if (point.empty()) continue;
    const size_t comma = point.find(',');
    const auto x = ParseNumber(point.substr(0, comma));
    // A third coordinate (z) is ignored: the frame is the plane's.
    const size_t comma2 = comma == std::string::npos ? comma : point.find(',', comma + 1);
    const auto y = comma == std::string::npos
                       ? std::nullopt
                       : ParseNumber(point.substr(comma + 1, comma2 == std::string::npos
                                                                 ? std::string::npos
                                                                 : comma2 - comma - 1));
    ok = x && y;
    if (ok) out.push_back({*x, *y});
  }
  if (!ok || out.size() < 2) {
    throw InvalidInput(net.Where(lane) + ": lane '" + std::string(lane.attribute("id").value()) +
                       "' needs shape=\"x,y x,y ...\" with at least two points, got \"" + text +
                       "\"");
  }
  return out;
}

Lane ReadLane(const std::filesystem::path& net_file, const std::string& edge_id,
              const std::string& who) {
  const XmlFile net = XmlFile::Load(net_file);
  const pugi::xml_node root = net.Root("net");
  for (const pugi::xml_node& edge : root.children("edge")) {
    if (edge_id != edge.attribute("id").value()) continue;
    std::vector<pugi::xml_node> lanes;
    for (const pugi::xml_node& lane : edge.children("lane")) lanes.push_back(lane);
    if (lanes.size() != 1) {
      throw InvalidInput(net.Where(edge) + ": edge '" + edge_id + "' has " +
                         std::to_string(lanes.size()) + " lanes; several lanes are " + kOutside +
                         " (single-lane strings only)");
    }
    Lane out;
    out.edge = edge_id;
    out.id = lanes[0].attribute("id").value();
    const auto length = ParseNumber(lanes[0].attribute("length").value());
    const auto speed = ParseNumber(lanes[0].attribute("speed").value());
    if (!length || !(*length > 0.0) || !speed || !(*speed > 0.0)) {
      throw InvalidInput(net.Where(lanes[0]) + ": lane '" + out.id +
                         "' needs numeric length > 0 and speed > 0");
    }
    out.length = *length;
    out.speed = *speed;
    out.shape = ReadShape(net, lanes[0]);
    return out;
  }
  throw InvalidInput(who + ": edge '" + edge_id + "' is not in the net file " + net_file.string());
}

// ---------------------------------------------------------------------------------------------
// Route files: structure SumoScenario does not keep (flows, stops, car-following elements).

struct RouteFileFacts {
  std::map<std::string, std::string> vtype_cf_model;  // vType id -> carFollowModel ("" = default)
};

void CheckRouteFile(const std::filesystem::path& file, RouteFileFacts& facts) {
  const XmlFile xml = XmlFile::Load(file);
  const pugi::xml_node root = xml.Root("routes");
  for (const pugi::xml_node& node : root.children()) {
    if (node.type() != pugi::node_element) continue;
    const std::string name = node.name();
    if (name == "flow") {
      throw InvalidInput(xml.Where(node) + ": <flow id=\"" + node.attribute("id").value() +
                         "\"> inserts vehicles over time; flows are " + kOutside +
                         " (write each vehicle as a <vehicle> departing at t = 0)");
    }
    if (name == "vType") {
      std::string model = node.attribute("carFollowModel").value();
      for (const pugi::xml_node& child : node.children()) {
        if (child.type() != pugi::node_element) continue;
        const std::string cname = child.name();
        if (StartsWith(cname, "carFollowing-")) {
          model = cname.substr(std::string("carFollowing-").size());
        } else if (cname != "param") {
          throw InvalidInput(xml.Where(child) + ": <" + cname + "> in <vType> is " + kOutside);
        }
      }
      facts.vtype_cf_model[node.attribute("id").value()] = model;
      continue;
    }
    if (name == "vehicle" || name == "trip") {
      for (const pugi::xml_node& child : node.children()) {
        if (child.type() != pugi::node_element) continue;
        const std::string cname = child.name();
        if (cname != "route" && cname != "param") {
          throw InvalidInput(xml.Where(child) + ": <" + cname + "> in <" + name + " id=\"" +
                             node.attribute("id").value() + "\"> is " + kOutside +
                             (cname == "stop" ? " (stops)" : ""));
        }
      }
      continue;
    }
    if (name == "route") continue;
    throw InvalidInput(xml.Where(node) + ": <" + name + "> is " + kOutside +
                       " (accepted in route files: <vType>, <route>, <vehicle>, <trip>)");
  }
}

// ---------------------------------------------------------------------------------------------
// vType attributes.

class VTypeReader {
 public:
  VTypeReader(const SumoVType* vtype, std::string vehicle_where)
      : vtype_(vtype), vehicle_where_(std::move(vehicle_where)) {}

  std::string Where() const { return vtype_ ? vtype_->where : vehicle_where_; }
  std::string Name() const {
    return vtype_ ? "vType '" + vtype_->id + "'" : "the default vType DEFAULT_VEHTYPE";
  }
  bool Has(const std::string& key) const {
    return vtype_ != nullptr && vtype_->attributes.count(key) > 0;
  }
  std::string Text(const std::string& key) const {
    return Has(key) ? vtype_->attributes.at(key) : std::string();
  }
  // SUMO's vClass defaults below are those of "passenger"; other classes must be explicit.
  bool PassengerDefaults() const { return !Has("vClass") || Text("vClass") == "passenger"; }

  double Number(const std::string& key) const {
    const auto v = ParseNumber(Text(key));
    if (!v) {
      throw InvalidInput(Where() + ": " + Name() + " attribute " + key + "=\"" + Text(key) +
                         "\" is not a finite number");
    }
    return *v;
  }
  double Required(const std::string& key, const std::string& why) const {
    if (!Has(key)) {
      throw InvalidInput(Where() + ": " + Name() + " must set " + key + " explicitly for the " +
                         "ODE engine (" + why + ")");
    }
    return Number(key);
  }
  // A SUMO default that holds for vClass passenger.
  double PassengerDefault(const std::string& key, double fallback) const {
    if (Has(key)) return Number(key);
    if (!PassengerDefaults()) {
      throw InvalidInput(Where() + ": " + Name() + " has vClass=\"" + Text("vClass") + "\": set " +
                         key + " explicitly (only passenger defaults are known)");
    }
    return fallback;
  }

  const SumoVType* vtype() const { return vtype_; }

 private:
  const SumoVType* vtype_;
  std::string vehicle_where_;
};

[[noreturn]] void FailVehicle(const SumoVehicle& v, const std::string& msg) {
  throw InvalidInput(v.where + ": vehicle '" + v.id + "' " + msg);
}

bool HarmlessHumanAttribute(const std::string& key) {
  static const std::set<std::string> kAllowed{"id",
                                              "carFollowModel",
                                              "vClass",
                                              "length",
                                              "minGap",
                                              "maxSpeed",
                                              "accel",
                                              "decel",
                                              "emergencyDecel",
                                              "apparentDecel",
                                              "tau",
                                              "delta",
                                              "stepping",
                                              "speedFactor",
                                              "speedDev",
                                              "collisionMinGapFactor",
                                              "sigma",
                                              "color",
                                              "width",
                                              "height",
                                              "guiShape",
                                              "imgFile",
                                              "emissionClass",
                                              "personCapacity",
                                              "containerCapacity",
                                              "laneChangeModel",
                                              "latAlignment",
                                              "minGapLat",
                                              "maxSpeedLat",
                                              "actionStepLength",
                                              "boardingDuration",
                                              "loadingDuration"};
  return kAllowed.count(key) > 0 || StartsWith(key, "lc") || StartsWith(key, "jm");
}

// SUMO 1.15 defaults for vClass passenger (used only when an attribute is absent).
constexpr double kDefaultLength = 5.0;
constexpr double kDefaultMinGap = 2.5;
constexpr double kDefaultDecel = 4.5;
constexpr double kDefaultEmergencyDecel = 9.0;
constexpr double kDefaultDelta = 4.0;
constexpr double kDefaultStepping = 0.25;

void CheckActionStep(const VTypeReader& vt, double step_length) {
  if (vt.Has("actionStepLength") &&
      std::abs(vt.Number("actionStepLength") - step_length) > 1e-9 * step_length) {
    throw InvalidInput(vt.Where() + ": " + vt.Name() + " actionStepLength=\"" +
                       vt.Text("actionStepLength") + "\" differs from the step length " +
                       Num(step_length) + " s; reaction times are " + kOutside);
  }
}

void FillHuman(const VTypeReader& vt, const std::string& cf_model, const Lane& lane,
               double step_length, OdeVehicle& veh) {
  if (cf_model != "IDM") {
    throw InvalidInput(vt.Where() + ": vehicle '" + veh.id + "' is driven by SUMO with " +
                       vt.Name() + ", carFollowModel \"" +
                       (cf_model.empty() ? std::string("Krauss (SUMO's default)") : cf_model) +
                       "\"; the ODE engine models SUMO-driven vehicles with IDM only "
                       "(set carFollowModel=\"IDM\", or make it an <acc> or <profile> vehicle)");
  }
  if (vt.vtype() != nullptr) {
    for (const auto& [key, value] : vt.vtype()->attributes) {
      if (!HarmlessHumanAttribute(key)) {
        throw InvalidInput(vt.Where() + ": " + vt.Name() + " attribute " + key + "=\"" + value +
                           "\" is " + kOutside);
      }
    }
  }
  const std::string why_explicit = "SUMO's passenger defaults are not the paper's";
  // Desired speed v0 = min(maxSpeed, lane speed x speedFactor): needs a deterministic factor.
  if (!vt.Has("speedFactor") || vt.Number("speedFactor") != 1.0 || !vt.Has("speedDev") ||
      vt.Number("speedDev") != 0.0) {
    throw InvalidInput(vt.Where() + ": " + vt.Name() + " needs speedFactor=\"1\" speedDev=\"0\" " +
                       "(got speedFactor=\"" + vt.Text("speedFactor") + "\" speedDev=\"" +
                       vt.Text("speedDev") + "\"): a random or scaled desired speed is " +
                       kOutside);
  }
  CheckActionStep(vt, step_length);
  IdmParams p;
  const double max_speed = vt.Required("maxSpeed", why_explicit);
  p.v0 = std::min(max_speed, lane.speed);
  p.T = vt.Required("tau", why_explicit);
  p.s0 = vt.Required("minGap", why_explicit);
  p.a = vt.Required("accel", why_explicit);
  p.b = vt.Required("decel", why_explicit);
  p.delta = vt.Has("delta") ? vt.Number("delta") : kDefaultDelta;
  const double emergency = vt.PassengerDefault("emergencyDecel", kDefaultEmergencyDecel);
  veh.length_m = vt.Required("length", why_explicit);
  veh.min_gap_m = p.s0;
  const double stepping = vt.Has("stepping") ? vt.Number("stepping") : kDefaultStepping;
  if (!(stepping > 0.0)) {
    throw InvalidInput(vt.Where() + ": " + vt.Name() + " stepping must be > 0");
  }
  veh.idm_stepping_s = stepping;
  ActuatorLimits lim;
  lim.accel_max = p.a;
  // SUMO's IDM brakes at most by max(decel, emergencyDecel) per step (MSCFModel::finalizeSpeed
  // with MSCFModel_IDM::minNextSpeed); the speed stays in [0, maxSpeed].
  lim.decel_max = std::max(p.b, emergency);
  lim.speed_max = max_speed;
  try {
    veh.controller =
        std::make_shared<AccController>(MakeIdmLaw(p), lim, kHumanSensorRange);
  } catch (const InvalidInput& e) {
    throw InvalidInput(vt.Where() + ": " + vt.Name() + ": " + e.what());
  }
  veh.speed_max_mps = max_speed;
}

}  // namespace

namespace {

// The scenario's files and the experiment's attacks, as far as the ODE engine models them.
RouteFileFacts CheckScenarioFiles(const Experiment& exp, const SumoScenario& sc) {
  CheckConfig(sc.config);
  if (!exp.sumo_additional.empty()) {
    throw InvalidInput(exp.file.string() + ": <sumo additional=...> loads SUMO additional files, "
                       "which are " + kOutside);
  }
  if (!sc.Complete()) {
    throw InvalidInput(sc.unread.front() + " (the ODE engine reads every route file itself)");
  }
  RouteFileFacts facts;
  for (const auto& file : sc.route_files) CheckRouteFile(file, facts);
  if (!sc.flow_ids.empty()) {  // CheckRouteFile throws first; kept for safety
    throw InvalidInput(sc.config.string() + ": flows are " + kOutside);
  }
  for (size_t i = 0; i < exp.attacks.attacks.size(); ++i) {
    if (exp.attacks.attacks[i]->vehicles().empty()) {
      throw InvalidInput(exp.attacks.where[i] + ": attack '" + exp.attacks.attacks[i]->id() +
                         "' chooses its targets at departure (vType, share or count), which is " +
                         kOutside + " (name the targets with vehicles=\"...\")");
    }
  }
  if (sc.vehicles.empty()) {
    throw InvalidInput(sc.config.string() + ": the route files define no <vehicle>");
  }
  return facts;
}

// All vehicles on one edge, each on a one-edge route.
void CheckOneEdge(const SumoScenario& sc) {
  const SumoVehicle& first = sc.vehicles.front();
  for (const SumoVehicle& v : sc.vehicles) {
    if (v.route_edges.empty()) {
      throw InvalidInput(v.where + ": vehicle '" + v.id +
                         "': its route could not be resolved (write route=\"ID\" of a <route> "
                         "defined before it, or an inner <route edges=\"...\"/>)");
    }
    const bool trip_on_one_edge = v.route_edges.size() == 2 && v.route_edges[0] == v.route_edges[1];
    if (v.route_edges.size() != 1 && !trip_on_one_edge) {
      std::string edges;
      for (const auto& e : v.route_edges) edges += (edges.empty() ? "" : " ") + e;
      throw InvalidInput(v.where + ": vehicle '" + v.id + "' drives over several edges (" + edges +
                         "); routes longer than one edge are " + kOutside);
    }
    if (v.route_edges[0] != first.route_edges[0]) {
      throw InvalidInput(v.where + ": vehicle '" + v.id + "' drives on edge '" + v.route_edges[0] +
                         "' but vehicle '" + first.id + "' on '" + first.route_edges[0] +
                         "'; the ODE engine models one string on one edge");
    }
  }
}

std::optional<std::string> Attribute(const SumoVehicle& v, const char* key) {
  const auto it = v.attributes.find(key);
  if (it == v.attributes.end()) return std::nullopt;
  return it->second;
}

// The <vehicle> element itself: known attributes, departure at t = 0 on lane 0, a numeric
// departPos on the lane and a numeric departSpeed.
OdeVehicle ReadDeparture(const SumoVehicle& v, const Lane& lane) {
  static const std::set<std::string> kVehicleAttributes{
      "id",          "type",       "route", "depart", "departPos",
      "departSpeed", "departLane", "color", "from",   "to"};
  static const std::set<std::string> kLaneKeywords{"first", "best", "free", "random", "allowed"};
  for (const auto& [key, value] : v.attributes) {
    if (!kVehicleAttributes.count(key)) {
      FailVehicle(v, "attribute " + key + "=\"" + value + "\" is " + kOutside);
    }
  }
  const auto depart = Attribute(v, "depart");
  const auto depart_time = depart ? ParseNumber(*depart) : std::nullopt;
  if (!depart_time || *depart_time != 0.0) {
    FailVehicle(v, "departs at depart=\"" + depart.value_or("") +
                       "\"; departures after t = 0 (or not numeric) are " + kOutside);
  }
  if (const auto dl = Attribute(v, "departLane")) {
    const auto n = ParseNumber(*dl);
    if (!(kLaneKeywords.count(*dl) || (n && *n == 0.0))) {
      FailVehicle(v, "has departLane=\"" + *dl + "\" on the single-lane edge '" + lane.edge + "'");
    }
  }
  OdeVehicle veh;
  veh.id = v.id;
  veh.where = v.where;
  const auto pos_text = Attribute(v, "departPos");
  const auto pos = pos_text ? ParseNumber(*pos_text) : std::nullopt;
  if (!pos || *pos < 0.0 || *pos > lane.length) {
    FailVehicle(v, "needs a numeric departPos in [0, " + Num(lane.length) + "] m (got \"" +
                       pos_text.value_or("") +
                       "\"); SUMO's keywords and negative positions are " + kOutside);
  }
  veh.depart_pos_m = *pos;
  if (const auto sp = Attribute(v, "departSpeed")) {
    const auto speed = ParseNumber(*sp);
    if (!speed || *speed < 0.0) {
      FailVehicle(v, "needs a numeric departSpeed >= 0 (got \"" + *sp +
                         "\"); SUMO's keywords are " + kOutside);
    }
    veh.depart_speed_mps = *speed;
  }
  return veh;
}

// The vType the vehicle drives with (after an <acc setType>, as the SUMO engine switches it at
// departure); null for SUMO's default vType.
const SumoVType* VTypeOf(const Experiment& exp, const SumoScenario& sc, const RouteFileFacts& facts,
                         const SumoVehicle& v, OdeVehicle& veh) {
  veh.type = v.type;
  if (const AccAssignment* rule = exp.AccRuleFor(v.id, v.type); rule && !rule->set_type.empty()) {
    veh.type = rule->set_type;
  }
  const SumoVType* vtype = nullptr;
  if (veh.type != "DEFAULT_VEHTYPE" || sc.vtypes.count(veh.type)) {
    const auto it = sc.vtypes.find(veh.type);
    if (it == sc.vtypes.end()) {
      FailVehicle(v, "has type \"" + veh.type + "\", which no <vType> defines");
    }
    vtype = &it->second;
  }
  if (vtype != nullptr && !facts.vtype_cf_model.count(veh.type)) {
    throw InvalidInput(vtype->where + ": vType '" + veh.type +
                       "' is not in a route file "
                       "(vType distributions and additional files are " +
                       kOutside + ")");
  }
  return vtype;
}

// Who drives it (the experiment's <acc> controller, a <profile>, or SUMO's IDM) and its size.
void FillDriver(const Experiment& exp, const RouteFileFacts& facts, const Lane& lane,
                const SumoVehicle& v, const SumoVType* vtype, OdeVehicle& veh) {
  const VTypeReader vt(vtype, v.where);
  const auto cf = facts.vtype_cf_model.find(veh.type);
  const std::string cf_model = cf == facts.vtype_cf_model.end() ? "" : cf->second;
  if (const AccAssignment* rule = exp.AccRuleFor(v.id, v.type)) {
    veh.kind = DriverKind::kAcc;
    const ControllerSpec& spec = exp.controllers.at(rule->controller);
    if (spec.sumo_supervisor) {
      throw InvalidInput(spec.where + ": controller '" + spec.id +
                         "' has supervisor=\"sumo\" "
                         "(SUMO's own safe speed caps the ACC), which is " +
                         kOutside);
    }
    veh.controller = spec.controller;
    veh.speed_max_mps = veh.controller->limits().speed_max;
  } else if (const SpeedProfile* prof = exp.ProfileFor(v.id)) {
    veh.kind = DriverKind::kProfile;
    veh.profile = prof;
    veh.speed_max_mps = std::numeric_limits<double>::infinity();
  } else {
    veh.kind = DriverKind::kHuman;
    FillHuman(vt, cf_model, lane, exp.step_length, veh);
  }
  veh.decel_mps2 = vt.PassengerDefault("decel", kDefaultDecel);
  veh.emergency_decel_mps2 = vt.PassengerDefault("emergencyDecel", kDefaultEmergencyDecel);
  if (veh.kind != DriverKind::kHuman) {
    CheckActionStep(vt, exp.step_length);
    veh.length_m = vt.PassengerDefault("length", kDefaultLength);
    veh.min_gap_m = vt.PassengerDefault("minGap", kDefaultMinGap);
  }
  if (!(veh.length_m > 0.0) || !(veh.min_gap_m >= 0.0)) {
    throw InvalidInput(vt.Where() + ": " + vt.Name() + " needs length > 0 and minGap >= 0");
  }
  // SUMO refuses a departure speed above the vehicle's or the lane's limit.
  double limit = lane.speed;
  if (vt.Has("maxSpeed")) limit = std::min(limit, vt.Number("maxSpeed"));
  if (veh.depart_speed_mps > limit) {
    FailVehicle(v, "departs at departSpeed=" + Num(veh.depart_speed_mps) + " m/s, above " +
                       Num(limit) +
                       " m/s (min of lane speed and vType maxSpeed), which SUMO refuses");
  }
}

// Front to back by departPos; successive vehicles may not overlap.
void OrderFrontToBack(OdeScenario& out) {
  std::stable_sort(
      out.vehicles.begin(), out.vehicles.end(),
      [](const OdeVehicle& a, const OdeVehicle& b) { return a.depart_pos_m > b.depart_pos_m; });
  for (size_t i = 1; i < out.vehicles.size(); ++i) {
    const OdeVehicle& lead = out.vehicles[i - 1];
    const OdeVehicle& veh = out.vehicles[i];
    const double spacing = lead.depart_pos_m - lead.length_m - veh.depart_pos_m;
    if (!(spacing > 0.0)) {
      throw InvalidInput(veh.where + ": vehicle '" + veh.id + "' departs at spacing " +
                         Num(spacing) + " m to vehicle '" + lead.id +
                         "' (they overlap); SUMO would delay its insertion, which is " + kOutside);
    }
  }
}

}  // namespace

std::array<double, 2> LanePoint(const OdeScenario& sc, double pos) {
  const std::vector<std::array<double, 2>>& shape = sc.lane_shape;
  if (shape.size() < 2) return {pos, 0.0};  // a scenario built without a net file
  const auto dist = [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return std::hypot(b[0] - a[0], b[1] - a[1]);
  };
  double shape_length = 0.0;
  for (size_t i = 1; i < shape.size(); ++i) shape_length += dist(shape[i - 1], shape[i]);
  // SUMO: pos * max(POSITION_EPS, shape length) / lane length, then PositionVector's offset.
  const double offset = pos * (std::max(0.1, shape_length) / sc.lane_length_m);
  double seen = 0.0;
  for (size_t i = 0; i + 1 < shape.size(); ++i) {
    const double next = dist(shape[i], shape[i + 1]);
    if (seen + next > offset) {
      const double f = (offset - seen) / next;
      return {shape[i][0] + (shape[i + 1][0] - shape[i][0]) * f,
              shape[i][1] + (shape[i + 1][1] - shape[i][1]) * f};
    }
    seen += next;
  }
  return shape.back();
}

OdeScenario LoadOdeScenario(const Experiment& exp) {
  // Read once by the experiment loader (no additional files here: refused below).
  const SumoScenario sc = exp.scenario ? *exp.scenario : LoadSumoScenario(exp.sumo_config);
  const RouteFileFacts facts = CheckScenarioFiles(exp, sc);
  CheckOneEdge(sc);
  const SumoVehicle& first = sc.vehicles.front();
  const Lane lane = ReadLane(sc.net_file, first.route_edges[0], first.where);
  OdeScenario out;
  out.edge_id = lane.edge;
  out.lane_id = lane.id;
  out.lane_length_m = lane.length;
  out.lane_speed_mps = lane.speed;
  out.lane_shape = lane.shape;
  for (const SumoVehicle& v : sc.vehicles) {
    OdeVehicle veh = ReadDeparture(v, lane);
    const SumoVType* vtype = VTypeOf(exp, sc, facts, v, veh);
    FillDriver(exp, facts, lane, v, vtype, veh);
    out.vehicles.push_back(std::move(veh));
  }
  OrderFrontToBack(out);
  return out;
}

}  // namespace accattack
