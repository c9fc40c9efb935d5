#include "io/controller_loader.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "model/law_registry.h"
#include "util/error.h"

namespace accattack {

namespace {

// What every model reads: id, model, supervisor, the actuator limits, the radar range and what
// a non-finite acceleration of the law does.
struct Common {
  ActuatorLimits limits;
  double range = 200.0;
  NonFiniteAccel nonfinite = NonFiniteAccel::kError;
};

Common ReadCommon(const ElementReader& r) {
  Common c;
  if (const std::optional<std::string> nf = r.OptionalString("nonFiniteAccel")) {
    if (*nf == "hold") {
      c.nonfinite = NonFiniteAccel::kHold;
    } else if (*nf != "error") {
      r.Fail("nonFiniteAccel=\"" + *nf + "\": expected error or hold");
    }
  }
  c.limits.accel_max = r.Double("accelMax", c.limits.accel_max);
  c.limits.decel_max = r.Double("decelMax", c.limits.decel_max);
  c.limits.speed_max = r.Double("speedMax", c.limits.speed_max);
  c.limits.lag_s = r.Double("actuatorLag", c.limits.lag_s);
  c.range = r.Double("sensorRange", c.range, kSensorRangeRange);
  return c;
}

// The controller's own attributes, every model's: then the V2V receiver's (a law that reads
// beacons) and the law's own (model/law_registry.h).
const char* const kCommonAttributes[] = {"id",         "model",       "accelMax",
                                         "decelMax",   "speedMax",    "sensorRange",
                                         "supervisor", "beyondEmergencyDecel", "nonFiniteAccel",
                                         "actuatorLag"};
const char* const kV2vLinkAttributes[] = {"beaconRate", "beaconLatency", "beaconLoss",
                                          "beaconTimeout"};

V2vLinkParams ReadLink(const ElementReader& r) {
  V2vLinkParams l;
  l.rate_hz = r.Double("beaconRate", l.rate_hz);
  l.latency_s = r.Double("beaconLatency", l.latency_s);
  l.loss = r.Double("beaconLoss", l.loss);
  l.timeout_s = r.Double("beaconTimeout", l.timeout_s);
  return l;
}

// A law's attributes: those of one <controller> element. Remembers whether a read failed (an
// attribute that is no number, a value the reader refused), as opposed to the law's own
// Validate() refusing the values read.
class ElementAttributes final : public LawAttributes {
 public:
  ElementAttributes(const ElementReader& r, double speed_max, double step_length)
      : r_(r), speed_max_(speed_max), step_length_(step_length) {}
  // `read()`'s value; read_failed() stays true if it throws.
  template <typename F>
  auto Read(F read) const -> decltype(read()) {
    read_failed_ = true;
    auto value = read();
    read_failed_ = false;
    return value;
  }
  std::optional<double> OptionalDouble(const char* name) const override {
    return Read([&] { return r_.OptionalDouble(name); });
  }
  double Double(const char* name, double fallback) const override {
    return Read([&] { return r_.Double(name, fallback); });
  }
  double Double(const char* name, double fallback, const ValueRange& range) const override {
    return Read([&] { return r_.Double(name, fallback, range); });
  }
  std::optional<std::string> OptionalString(const char* name) const override {
    return r_.OptionalString(name);
  }
  std::string String(const char* name) const override {
    return Read([&] { return r_.String(name); });
  }
  [[noreturn]] void Fail(const std::string& message) const override {
    read_failed_ = true;
    r_.Fail(message);
  }
  double speed_max() const override { return speed_max_; }
  double step_length() const override { return step_length_; }
  bool read_failed() const { return read_failed_; }

 private:
  const ElementReader& r_;
  double speed_max_;
  double step_length_;
  mutable bool read_failed_ = false;
};

[[noreturn]] void Fail(const XmlFile& xml, pugi::xml_node node, const std::string& message) {
  throw InvalidInput(xml.Where(node) + ": <controller> " + message);
}

// A beacon is sent at a step and used from the first step at least beaconLatency later
// (channel/beacon.h), so it arrives ceil(latency / step) steps old. If that age already exceeds
// beaconTimeout (e.g. latency 0.95 s, timeout 0.99 s at 0.1 s steps: every beacon arrives 1.0 s
// old), no beacon is ever fresh and the CACC never cooperates: refused, as latency >= timeout is.
void RequireFreshOnArrival(const XmlFile& xml, pugi::xml_node node, const V2vLinkParams& l,
                           double step_length) {
  if (!(step_length > 0.0)) return;
  const double steps = std::ceil((l.latency_s - 1e-9) / step_length);
  const double age_s = std::max(0.0, steps) * step_length;
  if (age_s <= l.timeout_s + 1e-9) return;
  Fail(xml, node, "V2V beaconLatency=" + FormatNumber(l.latency_s) + " s arrives " +
                      FormatNumber(age_s) + " s old at step-length " + FormatNumber(step_length) +
                      " s (beacons are delivered at steps), more than beaconTimeout=" +
                      FormatNumber(l.timeout_s) +
                      " s: no beacon would ever be fresh enough to use (the CACC would never "
                      "cooperate); expected ceil(beaconLatency / step-length) x step-length <= "
                      "beaconTimeout");
}

std::shared_ptr<const AccController> ReadModel(const XmlFile& xml, pugi::xml_node node,
                                              const std::string& model, double step_length) {
  const LawEntry* law = FindLaw(model);
  if (law == nullptr) {
    Fail(xml, node, "attribute model=\"" + model + "\": expected " + LawNamesText());
  }
  std::vector<std::string> allowed(std::begin(kCommonAttributes), std::end(kCommonAttributes));
  if (law->v2v_link) {
    allowed.insert(allowed.end(), std::begin(kV2vLinkAttributes), std::end(kV2vLinkAttributes));
  }
  allowed.insert(allowed.end(), law->attributes.begin(), law->attributes.end());
  const ElementReader r(xml, node, allowed);
  const Common c = ReadCommon(r);
  // Every attribute is read before any value is judged: the law's attributes, the V2V
  // receiver's, then the law's Validate() (in its constructor) and the controller's checks.
  const ElementAttributes attributes(r, c.limits.speed_max, step_length);
  std::shared_ptr<const CarFollowingLaw> made;
  try {
    made = law->read(attributes);
  } catch (const InvalidInput&) {
    if (!attributes.read_failed() && law->v2v_link) ReadLink(r);  // its errors come first
    throw;
  }
  const V2vLinkParams link = law->v2v_link ? ReadLink(r) : V2vLinkParams{};
  return std::make_shared<AccController>(std::move(made), c.limits, c.range, link, c.nonfinite);
}

}  // namespace

ControllerSpec ReadController(const XmlFile& xml, pugi::xml_node node, double step_length) {
  for (const char* required : {"id", "model"}) {
    if (!node.attribute(required)) {
      Fail(xml, node, "is missing the required attribute '" + std::string(required) + "'");
    }
  }
  ControllerSpec spec;
  spec.id = node.attribute("id").value();
  spec.model = node.attribute("model").value();
  spec.where = xml.Where(node);
  try {
    spec.controller = ReadModel(xml, node, spec.model, step_length);
    RequireFreshOnArrival(xml, node, spec.controller->v2v(), step_length);
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    if (msg.rfind(xml.path().string(), 0) == 0) throw;  // already located
    Fail(xml, node, msg);
  }
  // The model's reader has accepted every attribute present, supervisor among them.
  const std::string supervisor =
      node.attribute("supervisor") ? node.attribute("supervisor").value() : "none";
  if (supervisor != "none" && supervisor != "sumo") {
    Fail(xml, node, "supervisor=\"" + supervisor + "\": expected none or sumo");
  }
  spec.sumo_supervisor = supervisor == "sumo";
  const std::string beyond = node.attribute("beyondEmergencyDecel")
                                 ? node.attribute("beyondEmergencyDecel").value()
                                 : "error";
  if (beyond != "error" && beyond != "count") {
    Fail(xml, node, "beyondEmergencyDecel=\"" + beyond + "\": expected error or count");
  }
  spec.refuse_beyond_emergency_decel = beyond == "error";
  return spec;
}

}  // namespace accattack
