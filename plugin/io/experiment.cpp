#include "io/experiment.h"

#include <cmath>
#include <algorithm>
#include <set>

#include "io/controller_loader.h"
#include "io/sumo_scenario.h"
#include "io/xml_file.h"
#include "util/error.h"
#include "util/seeded_hash.h"
#include "util/file_status.h"

namespace accattack {

double SpeedProfile::SpeedAt(double t) const {
  const double v = (*speed)(t);
  if (!std::isfinite(v) || v < 0.0) {
    throw InvalidInput(where + ": speed profile gives " + FormatNumber(v) + " m/s at t = " +
                       FormatNumber(t) + " s, expected a finite speed >= 0");
  }
  return v;
}

const AccController* Experiment::ControllerFor(const std::string& vehicle) const {
  for (const auto& a : acc) {
    for (const auto& v : a.vehicles) {
      if (v == vehicle) return controllers.at(a.controller).controller.get();
    }
  }
  return nullptr;
}

bool VehicleSelector::Selects(const std::string& id, const std::string& type) const {
  if (!vehicles.empty()) return std::find(vehicles.begin(), vehicles.end(), id) != vehicles.end();
  if (!vtype.empty()) return vtype == type;
  return share && UniformFromId(static_cast<std::uint64_t>(seed), id) < *share;
}

const AccAssignment* Experiment::AccRuleFor(const std::string& vehicle,
                                            const std::string& vtype) const {
  for (const auto& a : acc) {
    if (a.Selects(vehicle, vtype)) return &a;
  }
  return nullptr;
}

TrajectoryFilter ParseTrajectoryFilter(const std::string& text) {
  if (text == "all") return TrajectoryFilter::kAll;
  if (text == "acc") return TrajectoryFilter::kAcc;
  if (text == "attacked") return TrajectoryFilter::kAttacked;
  if (text == "none") return TrajectoryFilter::kNone;
  throw InvalidInput("trajectories=\"" + text + "\": expected all, acc, attacked or none");
}

const ProbeSpec* Experiment::ProbeFor(const std::string& vehicle, const std::string& vtype) const {
  for (const auto& p : probes) {
    if (p.select.Selects(vehicle, vtype)) return &p;
  }
  return nullptr;
}

double ProbeSpec::SpeedAfter(double v_at_mps, double elapsed_s) const {
  return std::min(v_at_mps, std::max(until_mps, v_at_mps - decel_mps2 * elapsed_s));
}

const SpeedProfile* Experiment::ProfileFor(const std::string& vehicle) const {
  for (const auto& p : profiles) {
    for (const auto& v : p.vehicles) {
      if (v == vehicle) return &p;
    }
  }
  return nullptr;
}

namespace {

// Every vehicle id and vType named must be one the scenario defines. When a SUMO file could
// not be read up front, ids this reader does not know are left to the run (which checks vTypes
// against SUMO after load and reports named vehicles that never depart).
void CheckVehicles(Experiment& exp) {
  if (!exp.scenario) {
    exp.scenario = std::make_shared<const SumoScenario>(
        LoadSumoScenario(exp.sumo_config, exp.sumo_additional));
  }
  const SumoScenario& sc = *exp.scenario;
  for (const auto& m : exp.mentions) {
    if (sc.Defines(m.vehicle)) continue;
    if (!sc.Complete()) {
      exp.unverified_vehicles.push_back(m);
      continue;
    }
    throw InvalidInput(m.where + ": vehicle '" + m.vehicle + "' is not defined by the scenario " +
                       exp.sumo_config.string());
  }
  for (const auto& t : exp.vtypes_named) {
    if (!sc.DefinesVType(t.vehicle) && sc.Complete()) {
      throw InvalidInput(t.where + ": vType '" + t.vehicle + "' is not defined by the scenario " +
                         exp.sumo_config.string());
    }
  }
}

void AddAttackMentions(Experiment& exp) {
  for (size_t i = 0; i < exp.attacks.attacks.size(); ++i) {
    for (const auto& v : exp.attacks.attacks[i]->vehicles()) {
      exp.mentions.push_back({v, exp.attacks.where[i]});
    }
    if (const auto* t = std::get_if<VTypeTargets>(&exp.attacks.attacks[i]->targets())) {
      exp.vtypes_named.push_back({t->vtype, exp.attacks.where[i]});
    }
  }
}

}  // namespace

namespace {

// What the element readers of one experiment file share.
struct ExperimentFile {
  const XmlFile& xml;
  pugi::xml_node root;
  const std::map<std::string, double>& constants;
  Experiment& exp;
  std::map<std::string, std::string> claimed;  // vehicle -> where it got its driver

  // The only <name> element (null if absent and not required).
  pugi::xml_node Single(const char* name, bool required) const {
    pugi::xml_node first = root.child(name);
    if (!first && required) {
      throw InvalidInput(xml.Where(root) + ": <experiment> needs a <" + name + "> element");
    }
    if (first && first.next_sibling(name)) {
      throw InvalidInput(xml.Where(first.next_sibling(name)) + ": second <" + name +
                         "> element; only one is allowed");
    }
    return first;
  }
  // A vehicle gets its driver (controller or profile) from one element only.
  void Claim(const ElementReader& r, const std::string& v) {
    auto [it, fresh] = claimed.emplace(v, r.Where());
    if (!fresh) r.Fail("vehicle '" + v + "' is already controlled (" + it->second + ")");
    exp.mentions.push_back({v, r.Where()});
  }
};

// <sumo config additional step-length end seed/>
void ReadSumo(ExperimentFile& f) {
  const XmlFile& xml = f.xml;
  Experiment& exp = f.exp;
  const pugi::xml_node node = f.Single("sumo", true);
  ElementReader r(xml, node, {"config", "additional", "step-length", "end", "seed"});
  RejectUnknownChildren(xml, node, {});
  exp.sumo_config = xml.Resolve(r.String("config"));
  if (const std::string problem = RegularFileProblem(exp.sumo_config); !problem.empty()) {
    r.Fail("config=\"" + r.String("config") + "\": SUMO config " + exp.sumo_config.string() + " " +
           problem);
  }
  if (r.Has("additional")) {
    for (const auto& name : r.IdList("additional")) {
      const auto path = xml.Resolve(name);
      if (const std::string problem = RegularFileProblem(path); !problem.empty()) {
        r.Fail("additional=\"" + name + "\": file " + path.string() + " " + problem);
      }
      exp.sumo_additional.push_back(path);
    }
  }
  exp.step_length = r.Double("step-length", exp.step_length, kStepLengthRange);
  exp.end = r.Double("end", kEndRange);
  if (exp.end / exp.step_length > static_cast<double>(kMaxRunSteps)) {
    r.Fail("end=" + FormatNumber(exp.end) + " s at step-length=" + FormatNumber(exp.step_length) +
           " s is " + FormatNumber(std::round(exp.end / exp.step_length)) +
           " steps; more than 1e9 steps is refused");
  }
  exp.seed = r.Integer("seed", exp.seed, kSumoSeedMin, kSumoSeedMax);
}

void ReadControllers(ExperimentFile& f) {
  for (const pugi::xml_node& node : f.root.children("controller")) {
    RejectUnknownChildren(f.xml, node, {});
    ControllerSpec spec = ReadController(f.xml, node, f.exp.step_length);
    if (f.exp.controllers.count(spec.id)) {
      throw InvalidInput(spec.where + ": <controller> duplicate controller id '" + spec.id + "'");
    }
    f.exp.controllers.emplace(spec.id, std::move(spec));
  }
}

// The selector of <acc> and <probe>: exactly one of vehicles="ids", vType="type",
// share="fraction" (with an optional seed).
VehicleSelector ReadSelector(ExperimentFile& f, const ElementReader& r) {
  VehicleSelector sel;
  const int selectors = r.Has("vehicles") + r.Has("vType") + r.Has("share");
  if (selectors != 1) {
    r.Fail("needs exactly one of vehicles=\"ids\", vType=\"type\", share=\"fraction\" (has " +
           std::to_string(selectors) + ")");
  }
  if (r.Has("vehicles")) {
    sel.vehicles = r.IdList("vehicles");
  } else if (r.Has("vType")) {
    sel.vtype = r.String("vType");
    if (sel.vtype.empty()) r.Fail("vType=\"\" names no vehicle type");
    f.exp.vtypes_named.push_back({sel.vtype, r.Where()});
  } else {
    sel.share = r.Double("share");
    if (!(*sel.share >= 0.0 && *sel.share <= 1.0)) {
      r.Fail("share=" + FormatNumber(*sel.share) + ", expected a fraction in [0, 1]");
    }
  }
  if (r.Has("seed") && !sel.share) r.Fail("seed is only meaningful with share");
  sel.seed = r.Integer("seed", 0);
  return sel;
}

// <acc vehicles|vType|share [seed] [setType] controller/>
void ReadAcc(ExperimentFile& f, pugi::xml_node node) {
  Experiment& exp = f.exp;
  ElementReader r(f.xml, node, {"vehicles", "vType", "share", "seed", "setType", "controller"});
  RejectUnknownChildren(f.xml, node, {});
  AccAssignment a;
  a.controller = r.String("controller");
  a.where = r.Where();
  static_cast<VehicleSelector&>(a) = ReadSelector(f, r);
  for (const auto& v : a.vehicles) f.Claim(r, v);
  if (auto t = r.OptionalString("setType")) {
    a.set_type = *t;
    exp.vtypes_named.push_back({a.set_type, a.where});
  }
  if (!exp.controllers.count(a.controller)) {
    r.Fail("controller=\"" + a.controller + "\" is not defined by a <controller> element");
  }
  exp.acc.push_back(std::move(a));
}

// <probe vehicles|vType|share [seed] at decel [until]/>: a vehicle named by id is named by one
// <probe> only; the probe starts within the run.
void ReadProbe(ExperimentFile& f, pugi::xml_node node) {
  Experiment& exp = f.exp;
  ElementReader r(f.xml, node, {"vehicles", "vType", "share", "seed", "at", "decel", "until"});
  RejectUnknownChildren(f.xml, node, {});
  ProbeSpec p;
  p.where = r.Where();
  p.select = ReadSelector(f, r);
  for (const auto& v : p.select.vehicles) {
    for (const auto& other : exp.probes) {
      const auto& ids = other.select.vehicles;
      if (std::find(ids.begin(), ids.end(), v) != ids.end()) {
        r.Fail("vehicle '" + v + "' is already probed (" + other.where + ")");
      }
    }
    exp.mentions.push_back({v, p.where});
  }
  p.at_s = r.Double("at", ValueRange{0.0, exp.end, false, true, "s"});
  p.decel_mps2 = r.Double("decel", kProbeDecelRange);
  p.until_mps = r.Double("until", 0.0, kSpeedRange);
  exp.probes.push_back(std::move(p));
}

// <profile vehicles speed [beacons]/>
void ReadProfile(ExperimentFile& f, pugi::xml_node node) {
  ElementReader r(f.xml, node, {"vehicles", "speed", "beacons"});
  RejectUnknownChildren(f.xml, node, {});
  SpeedProfile p;
  p.vehicles = r.IdList("vehicles");
  try {
    p.speed = std::make_shared<Expression>(Expression::Compile(r.String("speed"), "t", f.constants));
  } catch (const InvalidInput& e) {
    r.Fail(std::string("attribute speed: ") + e.what());
  }
  const std::string beacons = r.OptionalString("beacons").value_or("false");
  if (beacons != "true" && beacons != "false") {
    r.Fail("beacons=\"" + beacons + "\": expected true or false");
  }
  p.beacons = beacons == "true";
  p.where = r.Where();
  for (const auto& v : p.vehicles) f.Claim(r, v);
  f.exp.profiles.push_back(std::move(p));
}

// <metrics asvVehicles asvBegin asvEnd referenceSpeed/>: the ASV window lies within the run.
void ReadMetrics(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("metrics", false);
  if (!node) return;
  Experiment& exp = f.exp;
  ElementReader r(f.xml, node, {"asvVehicles", "asvBegin", "asvEnd", "referenceSpeed"});
  RejectUnknownChildren(f.xml, node, {});
  MetricsSpec m;
  m.asv_vehicles = r.IdList("asvVehicles");
  m.asv_begin = r.Double("asvBegin", 0.0, ValueRange{0.0, exp.end, false, true, "s"});
  m.asv_end = r.Double("asvEnd", exp.end);
  m.reference_speed = r.Double("referenceSpeed", kSpeedRange);
  m.where = r.Where();
  if (!(m.asv_end > m.asv_begin)) {
    r.Fail("asvEnd=" + FormatNumber(m.asv_end) + " must be greater than asvBegin=" +
           FormatNumber(m.asv_begin));
  }
  if (m.asv_end > exp.end) {
    r.Fail("asvEnd=" + FormatNumber(m.asv_end) + " is after the end of the run (" +
           FormatNumber(exp.end) + ")");
  }
  for (const auto& v : m.asv_vehicles) exp.mentions.push_back({v, r.Where()});
  exp.metrics = std::move(m);
}

// <output trajectories period/>: a period within the run (0: every step).
void ReadOutput(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("output", false);
  if (!node) return;
  ElementReader r(f.xml, node, {"trajectories", "period"});
  RejectUnknownChildren(f.xml, node, {});
  try {
    f.exp.output.trajectories =
        ParseTrajectoryFilter(r.OptionalString("trajectories").value_or("all"));
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
  f.exp.output.period = r.Double("period", 0.0, TrajectoryPeriodRange(f.exp.end));
}

// <fuel speedMax accelMin accelMax/>: FuelEnvelope::Validate() holds the ranges.
void ReadFuel(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("fuel", false);
  if (!node) return;
  FuelEnvelope& fuel = f.exp.fuel;
  ElementReader r(f.xml, node, {"speedMax", "accelMin", "accelMax"});
  RejectUnknownChildren(f.xml, node, {});
  fuel.speed_max_mps = r.Double("speedMax", fuel.speed_max_mps);
  fuel.accel_min_mps2 = r.Double("accelMin", fuel.accel_min_mps2);
  fuel.accel_max_mps2 = r.Double("accelMax", fuel.accel_max_mps2);
  try {
    fuel.Validate();
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
}

// <noise spacing relativeSpeed seed/>: SensorNoise::Validate() holds the ranges.
void ReadNoise(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("noise", false);
  if (!node) return;
  SensorNoise& noise = f.exp.noise;
  ElementReader r(f.xml, node, {"spacing", "relativeSpeed", "seed"});
  RejectUnknownChildren(f.xml, node, {});
  noise.sigma_s_m = r.Double("spacing", 0.0);
  noise.sigma_dv_mps = r.Double("relativeSpeed", 0.0);
  noise.seed = r.Integer("seed", 0);
  noise.where = r.Where();
  try {
    noise.Validate();
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
}

// <safety ttc drac pet range/>: SafetyThresholds::Validate() holds the ranges; the defaults are
// SUMO's SSM device's. ssm="false" keeps SUMO's SSM device off (docs/metrics.md).
void ReadSafety(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("safety", false);
  if (!node) return;
  ElementReader r(f.xml, node, {"ttc", "drac", "pet", "range", "ssm"});
  RejectUnknownChildren(f.xml, node, {});
  SafetyThresholds s;
  s.ttc_s = r.Double("ttc", s.ttc_s, kSafetyTtcRange);
  s.drac_mps2 = r.Double("drac", s.drac_mps2, kSafetyDracRange);
  s.pet_s = r.Double("pet", s.pet_s, kSafetyPetRange);
  s.range_m = r.Double("range", s.range_m, kSafetyRangeRange);
  s.where = r.Where();
  if (const auto ssm = r.OptionalString("ssm")) {
    if (*ssm != "true" && *ssm != "false") r.Fail("ssm=\"" + *ssm + "\": expected true or false");
    f.exp.safety_ssm = *ssm == "true";
  }
  f.exp.safety = std::move(s);
}

// The attributes a detector of this type allows (an unknown type fails with all of them).
ElementReader DetectorReader(const XmlFile& xml, pugi::xml_node node, DetectorType& type) {
  try {
    type = ParseDetectorType(node.attribute("type").as_string());
  } catch (const InvalidInput& e) {
    ElementReader(xml, node, {"id", "type", "threshold", "window", "sigma", "drift",
                              "sigmaSpacing", "sigmaRelativeSpeed", "accelNoise", "falseAlarm",
                              "rate", "latency", "beaconNoise", "seed", "minInterval",
                              "maxInterval", "maxAge", "maxSpeed", "maxAccel", "maxDecel",
                              "speedTolerance", "positionTolerance", "rangeTolerance", "length",
                              "appearanceRange"})
        .Fail(e.what());
  }
  switch (type) {
    case DetectorType::kConsistency:
      return ElementReader(xml, node, {"id", "type", "threshold", "window", "sigma", "drift"});
    case DetectorType::kKalman:
      return ElementReader(xml, node, {"id", "type", "threshold", "falseAlarm", "window",
                                       "sigmaSpacing", "sigmaRelativeSpeed", "accelNoise"});
    case DetectorType::kRdc:
      return ElementReader(xml, node, {"id", "type", "threshold", "window"});
    case DetectorType::kPlausibility:
      return ElementReader(xml, node, {"id", "type", "threshold", "window", "rate", "latency",
                                       "beaconNoise", "seed", "minInterval", "maxInterval",
                                       "maxAge", "maxSpeed", "maxAccel", "maxDecel",
                                       "speedTolerance", "positionTolerance",
                                       "rangeTolerance", "length", "appearanceRange"});
    case DetectorType::kCrosscheck:
      break;
  }
  return ElementReader(xml, node, {"id", "type", "threshold", "rate", "latency", "beaconNoise",
                                   "sigma", "drift", "seed"});
}

// kalman: threshold="NIS sum" or falseAlarm="probability per window" (the chi-square quantile
// of 2N degrees of freedom, N the window's steps).
double KalmanThreshold(const ElementReader& r, const KalmanParams& k, double step_length) {
  if (r.Has("threshold") == r.Has("falseAlarm")) {
    r.Fail("needs exactly one of threshold=\"NIS sum\" and falseAlarm=\"probability per window\"");
  }
  if (!r.Has("falseAlarm")) return r.Double("threshold");
  const double p = r.Double("falseAlarm");
  if (!(p > 0.0 && p < 1.0)) r.Fail("falseAlarm=" + FormatNumber(p) + ", expected a probability in (0, 1)");
  if (!(k.window_s > 0.0)) r.Fail("window=" + FormatNumber(k.window_s) + ", expected > 0");
  const double n = std::max(1.0, std::round(k.window_s / step_length));
  if (n > 100000) r.Fail("window=" + FormatNumber(k.window_s) + " s is more than 100000 steps");
  return Chi2QuantileEven(p, static_cast<int>(2 * n));
}

// The observer link's (ObserverLinkParams): given or not (a law's link is read where there is one).
void ReadObserverLink(const ElementReader& r, ObserverLinkParams& l) {
  l.rate_hz = r.OptionalDouble("rate");
  l.latency_s = r.OptionalDouble("latency");
  l.beacon_noise_mps = r.OptionalDouble("beaconNoise");
  l.seed = r.Integer("seed", 0);
}

void ReadPlausibility(const ElementReader& r, PlausibilityParams& p) {
  ReadObserverLink(r, p);
  p.window_s = r.Double("window", p.window_s);
  p.min_interval_s = r.Double("minInterval", p.min_interval_s);
  p.max_interval_s = r.Double("maxInterval", p.max_interval_s);
  p.max_age_s = r.Double("maxAge", p.max_age_s);
  p.max_speed_mps = r.Double("maxSpeed", p.max_speed_mps);
  p.max_accel_mps2 = r.Double("maxAccel", p.max_accel_mps2);
  p.max_decel_mps2 = r.Double("maxDecel", p.max_decel_mps2);
  p.speed_tol_mps = r.Double("speedTolerance", p.speed_tol_mps);
  p.position_tol_m = r.Double("positionTolerance", p.position_tol_m);
  p.range_tol_m = r.Double("rangeTolerance", p.range_tol_m);
  p.length_m = r.Double("length", p.length_m);
  p.appearance_range_m = r.Double("appearanceRange", p.appearance_range_m);
}

// The parameters of one detector; DetectorSpec::Validate() holds their ranges.
void ReadDetectorParams(const ElementReader& r, DetectorSpec& d, double step_length) {
  switch (d.type) {
    case DetectorType::kConsistency:
      d.consistency.window_s = r.Double("window", d.consistency.window_s);
      d.consistency.sigma_mps = r.Double("sigma", d.consistency.sigma_mps);
      d.consistency.drift = r.Double("drift", d.consistency.drift);
      d.threshold = r.Double("threshold");
      break;
    case DetectorType::kKalman:
      d.kalman.window_s = r.Double("window", d.kalman.window_s);
      d.kalman.sigma_s_m = r.Double("sigmaSpacing", d.kalman.sigma_s_m);
      d.kalman.sigma_dv_mps = r.Double("sigmaRelativeSpeed", d.kalman.sigma_dv_mps);
      d.kalman.accel_noise_mps2 = r.Double("accelNoise", d.kalman.accel_noise_mps2);
      d.threshold = KalmanThreshold(r, d.kalman, step_length);
      break;
    case DetectorType::kRdc:
      d.rdc.window_s = r.Double("window", d.rdc.window_s);
      d.threshold = r.Double("threshold");
      break;
    case DetectorType::kCrosscheck:
      ReadObserverLink(r, d.crosscheck);
      d.crosscheck.sigma_mps = r.Double("sigma", d.crosscheck.sigma_mps);
      d.crosscheck.drift = r.Double("drift", d.crosscheck.drift);
      d.threshold = r.Double("threshold");
      break;
    case DetectorType::kPlausibility:
      ReadPlausibility(r, d.plausibility);
      d.threshold = r.Double("threshold");
      break;
  }
}

void ReadDetector(ExperimentFile& f, pugi::xml_node node) {
  Experiment& exp = f.exp;
  DetectorSpec d;
  const ElementReader r = DetectorReader(f.xml, node, d.type);
  RejectUnknownChildren(f.xml, node, {});
  d.id = r.String("id");
  d.where = r.Where();
  // It names the column alarm_<id> and the files roc_<id>.*: no blank, line break, dot, comma,
  // quote or slash.
  if (d.id.empty() || d.id.find_first_of(" \t\r\n,.\"/") != std::string::npos) {
    r.Fail("id=\"" + d.id + "\", expected a non-empty name without spaces, line breaks, dots, "
           "commas, quotes or slashes (it names the column alarm_<id> and the files roc_<id>.*)");
  }
  for (const auto& other : exp.detectors) {
    if (other.id == d.id) r.Fail("duplicate detector id '" + d.id + "' (first at " + other.where + ")");
  }
  ReadDetectorParams(r, d, exp.step_length);
  d.Validate();  // its messages start with file:line
  for (const auto& [id, spec] : exp.controllers) {  // a law's link is a beacon reader's there
    if (spec.controller->law().UsesV2v()) {
      d.CheckAgainstLawLink(id, spec.where, spec.controller->v2v());
    } else {
      d.CheckObserverLink();  // its vehicles' detectors declare observer links
    }
  }
  exp.detectors.push_back(std::move(d));
}

// The only <name> child of a <mitigation>, or null.
pugi::xml_node SingleChild(const XmlFile& xml, pugi::xml_node parent, const char* name) {
  pugi::xml_node first = parent.child(name);
  if (first && first.next_sibling(name)) {
    throw InvalidInput(xml.Where(first.next_sibling(name)) + ": second <" + name +
                       "> in <mitigation>; only one is allowed");
  }
  return first;
}

// The children of <mitigation>: each action's parameters (the structs' Validate holds ranges).
void ReadFallbackParams(const XmlFile& xml, pugi::xml_node node, MitigationSpec& m) {
  if (const auto c = SingleChild(xml, node, "takeover")) {
    ElementReader r(xml, c, {"reactionTime", "v0", "T", "s0", "a", "b", "delta", "decelMax"});
    RejectUnknownChildren(xml, c, {});
    TakeoverParams& t = m.takeover;
    t.reaction_s = r.Double("reactionTime", t.reaction_s);
    t.idm.v0 = r.Double("v0", t.idm.v0);
    t.idm.T = r.Double("T", t.idm.T);
    t.idm.s0 = r.Double("s0", t.idm.s0);
    t.idm.a = r.Double("a", t.idm.a);
    t.idm.b = r.Double("b", t.idm.b);
    t.idm.delta = r.Double("delta", t.idm.delta);
    t.decel_max_mps2 = r.Double("decelMax", t.decel_max_mps2);
  }
  if (const auto c = SingleChild(xml, node, "conservative")) {
    ElementReader r(xml, c, {"extraGap", "extraTimeGap"});
    RejectUnknownChildren(xml, c, {});
    m.conservative.extra_gap_m = r.Double("extraGap", m.conservative.extra_gap_m);
    m.conservative.extra_time_gap_s = r.Double("extraTimeGap", m.conservative.extra_time_gap_s);
  }
  if (const auto c = SingleChild(xml, node, "fusion")) {
    ElementReader r(xml, c, {"beacon", "lookback", "leaderAccel", "sigmas", "exit", "exitAfter"});
    RejectUnknownChildren(xml, c, {});
    FusionParams& u = m.fusion;
    u.beacon_detector = r.OptionalString("beacon").value_or("");
    if (r.Has("beacon") && u.beacon_detector.empty()) r.Fail("beacon=\"\" names no detector");
    u.lookback_s = r.Double("lookback", u.lookback_s);
    u.leader_accel_mps2 = r.Double("leaderAccel", u.leader_accel_mps2);
    u.sigmas = r.Double("sigmas", u.sigmas);
    if (const auto exit = r.OptionalString("exit")) {
      if (*exit == "takeover") {
        u.exit = FallbackKind::kTakeover;
      } else if (*exit == "brake") {
        u.exit = FallbackKind::kBrake;
      } else {
        r.Fail("exit=\"" + *exit + "\", expected takeover or brake");
      }
    }
    u.exit_after_s = r.Double("exitAfter", u.exit_after_s);
  }
  if (const auto c = SingleChild(xml, node, "brake")) {
    ElementReader r(xml, c, {"decel", "speed"});
    RejectUnknownChildren(xml, c, {});
    m.brake.decel_mps2 = r.Double("decel", m.brake.decel_mps2);
    m.brake.speed_mps = r.Double("speed", m.brake.speed_mps);
  }
}

// <mitigation detector="ID[,ID]" action hold clean>: after the detectors it names.
void ReadMitigation(ExperimentFile& f) {
  const pugi::xml_node node = f.Single("mitigation", false);
  if (!node) return;
  ElementReader r(f.xml, node, {"detector", "action", "hold", "clean"});
  RejectUnknownChildren(f.xml, node, {"takeover", "conservative", "fusion", "brake"});
  MitigationSpec m;
  m.where = r.Where();
  const std::string action = r.String("action");  // its own message when missing
  try {
    m.action = ParseFallbackKind(action);
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
  const std::string detectors = r.String("detector");
  m.detectors = SplitIds(detectors, ", \t\r\n");
  if (m.detectors.empty()) r.Fail("detector=\"\" names no detector, expected ID[,ID]");
  // "kalman,,rdc": each comma separates two names.
  const std::vector<std::string> parts = SplitIds(detectors, ",");
  const size_t commas = static_cast<size_t>(std::count(detectors.begin(), detectors.end(), ','));
  bool blank_part = parts.size() != commas + 1;
  for (const auto& p : parts) blank_part = blank_part || SplitIds(p).empty();
  if (blank_part) {
    r.Fail("detector=\"" + detectors + "\": an empty name between commas, expected ID[,ID] (detector ids "
           "separated by single commas)");
  }
  for (const std::string& id : m.detectors) {
    const auto& ds = f.exp.detectors;
    const auto it = std::find_if(ds.begin(), ds.end(), [&](const DetectorSpec& d) { return d.id == id; });
    if (it == ds.end()) r.Fail("detector '" + id + "' is not declared by a <detector> element");
    const size_t index = static_cast<size_t>(it - ds.begin());
    if (std::find(m.detector_index.begin(), m.detector_index.end(), index) != m.detector_index.end()) {
      r.Fail("detector '" + id + "' is named twice");
    }
    m.detector_index.push_back(index);
  }
  m.hold_s = r.Double("hold", m.hold_s, kTimeRange);
  m.clean_s = r.Double("clean", m.clean_s, kTimeRange);
  ReadFallbackParams(f.xml, node, m);
  m.Validate();  // its messages start with file:line
  f.exp.mitigation = std::move(m);
  CheckMitigation(f.exp);
}

// <attacks file/> (or the override), loaded after everything else the experiment names.
void ReadAttacks(ExperimentFile& f, const std::optional<std::filesystem::path>& attacks_override) {
  Experiment& exp = f.exp;
  const pugi::xml_node node = f.Single("attacks", false);
  std::optional<std::filesystem::path> attacks_file = attacks_override;
  if (node) {
    ElementReader r(f.xml, node, {"file"});
    RejectUnknownChildren(f.xml, node, {});
    if (!attacks_file) attacks_file = f.xml.Resolve(r.String("file"));
  }
  exp.mentions_without_attacks = exp.mentions.size();
  exp.vtypes_without_attacks = exp.vtypes_named.size();
  AttackSet attacks;
  if (attacks_file) attacks = LoadAttacks(*attacks_file, f.constants);
  ReplaceAttacks(exp, std::move(attacks));
}

}  // namespace

namespace {
// The fusion's crosscheck detector: named by <fusion beacon>, or the experiment's only one.
size_t FusionBeaconIndex(const Experiment& exp, const MitigationSpec& m) {
  const std::string& id = m.fusion.beacon_detector;
  std::vector<size_t> crosschecks;
  for (size_t i = 0; i < exp.detectors.size(); ++i) {
    const DetectorSpec& d = exp.detectors[i];
    if (!id.empty() && d.id == id) {
      if (d.type != DetectorType::kCrosscheck) {
        throw InvalidInput(m.where + ": <fusion beacon=\"" + id + "\">: detector '" + id +
                           "' is a " + ToString(d.type) +
                           " detector; the beacons are a crosscheck detector's");
      }
      return i;
    }
    if (d.type == DetectorType::kCrosscheck) crosschecks.push_back(i);
  }
  if (!id.empty()) {
    throw InvalidInput(m.where + ": <fusion beacon=\"" + id + "\">: no detector '" + id + "'");
  }
  if (crosschecks.size() != 1) {
    throw InvalidInput(m.where + ": the fusion action reads the V2X beacons of a crosscheck "
                       "detector: the experiment has " + std::to_string(crosschecks.size()) +
                       " (name one with <fusion beacon=\"ID\"/>)");
  }
  return crosschecks.front();
}
}  // namespace

void CheckMitigation(Experiment& exp) {
  if (!exp.mitigation) return;
  MitigationSpec& m = *exp.mitigation;
  if (m.action == FallbackKind::kFusion || !m.fusion.beacon_detector.empty()) {
    m.fusion.beacon_index = FusionBeaconIndex(exp, m);
    m.fusion.beacon_detector = exp.detectors[m.fusion.beacon_index].id;
  }
  for (const auto& [id, spec] : exp.controllers) {
    try {
      (void)MakeFallbackControllers(m, *spec.controller);
    } catch (const InvalidInput& e) {
      throw InvalidInput(m.where + ": action=\"" + ToString(m.action) + "\" for controller '" +
                         id + "' (" + spec.where + "): " + e.what());
    }
  }
}

void SetMitigationAction(Experiment& exp, FallbackKind action) {
  if (!exp.mitigation) throw InvalidInput(exp.file.string() + " has no <mitigation>");
  exp.mitigation->action = action;
  CheckMitigation(exp);
}

ValueRange TrajectoryPeriodRange(double end_s) { return ValueRange{0.0, end_s, false, false, "s"}; }

Experiment LoadExperiment(const std::filesystem::path& file,
                          const std::optional<std::filesystem::path>& attacks_override,
                          const std::map<std::string, double>& constants) {
  const XmlFile xml = XmlFile::LoadOwn(file);
  const pugi::xml_node root = xml.Root("experiment");
  ElementReader(xml, root, {});
  RejectUnknownChildren(xml, root,
                        {"sumo", "controller", "acc", "profile", "attacks", "metrics", "output",
                         "fuel", "noise", "detector", "mitigation", "safety", "probe"});
  Experiment exp;
  exp.file = file;
  ExperimentFile f{xml, root, constants, exp, {}};
  ReadSumo(f);
  ReadControllers(f);
  for (const pugi::xml_node& node : root.children("acc")) ReadAcc(f, node);
  for (const pugi::xml_node& node : root.children("profile")) ReadProfile(f, node);
  for (const pugi::xml_node& node : root.children("probe")) ReadProbe(f, node);
  ReadMetrics(f);
  ReadOutput(f);
  ReadFuel(f);
  ReadNoise(f);
  ReadSafety(f);
  for (const pugi::xml_node& node : root.children("detector")) ReadDetector(f, node);
  ReadMitigation(f);
  ReadAttacks(f, attacks_override);
  return exp;
}

void ReplaceAttacks(Experiment& exp, AttackSet attacks) {
  exp.mentions.resize(exp.mentions_without_attacks);
  exp.vtypes_named.resize(exp.vtypes_without_attacks);
  exp.unverified_vehicles.clear();
  exp.attacks = std::move(attacks);
  AddAttackMentions(exp);
  CheckVehicles(exp);
  // With selection by vType or share, whether a named vehicle is ACC is decided at departure.
  const bool dynamic_acc = std::any_of(exp.acc.begin(), exp.acc.end(),
                                       [](const AccAssignment& a) { return a.vehicles.empty(); });
  for (size_t i = 0; i < exp.attacks.attacks.size() && !dynamic_acc; ++i) {
    for (const auto& v : exp.attacks.attacks[i]->vehicles()) {
      if (exp.ControllerFor(v) == nullptr) {
        throw InvalidInput(exp.attacks.where[i] + ": attack '" + exp.attacks.attacks[i]->id() +
                           "' targets vehicle '" + v +
                           "', which is not an ACC vehicle of the experiment " + exp.file.string());
      }
    }
  }
}

}  // namespace accattack
