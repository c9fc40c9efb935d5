#include "check/check.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "model/laws/ovrv_law.h"
#include "model/validate.h"
#include "util/error.h"
#include "util/version.h"

namespace accattack {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A criterion or real part this close to 0 is treated as 0 (round-off of the closed forms).
constexpr double kStabilityTolerance = 1e-12;

using Json = nlohmann::ordered_json;

Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

bool Targets(const SensorAttack* attack, const std::string& vehicle) {
  if (attack == nullptr) return false;
  const auto& v = attack->vehicles();
  return std::find(v.begin(), v.end(), vehicle) != v.end();
}

// The clock at which an attack's equilibrium and stability are analysed: its steady profile
// clock, one a vehicle can reach (the default clock for an attack of the paper's form at every
// instant).
AttackClock SteadyClock(const SensorAttack* attack, const CheckOptions& opt) {
  if (attack == nullptr || attack->Plain()) return AttackClock{};
  return SteadyProfileClock(*attack, opt.stealth);
}

VehicleLinearisation LineariseVehicle(const CarFollowingLaw& law, const SensorAttack* attack,
                                      double v, const double sensor_range,
                                      const CheckOptions& opt) {
  const StealthDomain& d = opt.stealth.domain;
  VehicleLinearisation out;
  const AttackClock clock = SteadyClock(attack, opt);
  out.equilibrium =
      FindAttackedEquilibrium(law, attack, v, d.s_min, d.s_max, opt.stealth.samples, clock);
  if (!out.equilibrium.exists) {
    out.note = out.equilibrium.note;
    return out;
  }
  MeasurementDomains md;
  md.s_lo = d.s_min;
  md.s_hi = d.s_max;
  if (d.dv_min <= 0.0 && d.dv_max >= 0.0) {
    md.dv_lo = d.dv_min;
    md.dv_hi = d.dv_max;
  }
  out.partials = AttackedLawPartials(law, attack, {out.equilibrium.spacing, 0.0, v, true},
                                     opt.stealth.derivative, md, clock);
  if (!out.partials.partials.IsFinite()) {
    out.note = "the partial derivatives at the equilibrium are not finite";
    return out;
  }
  out.available = true;
  if (!out.partials.trusted) {
    out.note = "the derivative of the attack at the equilibrium is not reliably estimated";
  }
  if (out.equilibrium.spacing > sensor_range) {
    out.note += std::string(out.note.empty() ? "" : "; ") + "the equilibrium spacing " +
                FormatShort(out.equilibrium.spacing) + " m is beyond the sensor range (" +
                FormatShort(sensor_range) + " m): the ACC would not see its leader there";
  }
  if (!out.equilibrium.note.empty()) {
    out.note += std::string(out.note.empty() ? "" : "; ") + out.equilibrium.note;
  }
  return out;
}

void AnalyseStability(StabilityAnalysis& st) {
  if (!st.vehicle.available) return;
  const RdcPartials& f = st.vehicle.partials.partials;
  st.eigenvalues = SortedEigenvalues(StringStateMatrix({f}));
  st.local_stable = std::all_of(st.eigenvalues.begin(), st.eigenvalues.end(),
                                [](const auto& e) { return e.real() < -kStabilityTolerance; });
  st.criterion = StringStabilityCriterion(f);
  // |G(j omega)| <= 1 says nothing about a follower that is not stable itself.
  st.string_stable = st.local_stable && st.criterion >= -kStabilityTolerance;
  st.homogeneous_peak = HomogeneousPeakGain(f);
}

// The platoon block of `st` for `law` (lag_s its controller's actuatorLag); `attack` null for
// the nominal analysis. Under an attack only a law whose transfer is its partials' is analysed
// (from the attacked partials); the others' own transfer is the attack-free one.
void AnalysePlatoon(StabilityAnalysis& st, const CarFollowingLaw& law, double lag_s,
                    const SensorAttack* attack) {
  if (!st.vehicle.available) return;
  const AttackedEquilibrium& eq = st.vehicle.equilibrium;
  const Observation at{eq.spacing, 0.0, eq.speed, true};
  FollowerTransfer t = law.PlatoonTransfer(at, lag_s);
  st.lag_s = lag_s;
  st.platoon_shown = lag_s > 0.0 || t.model != "partials";
  if (!st.platoon_shown) return;
  if (attack != nullptr) {
    if (t.model != "partials") {
      st.platoon_note = "the law's own transfer (" + t.model + ") is the attack-free one";
      return;
    }
    const RdcPartials& f = st.vehicle.partials.partials;
    t = LaggedFollowerTransfer(GainsOf({f.f_s, f.f_dv, f.f_v, 0.0, 0.0}), lag_s, "partials");
  }
  if (t.model == "partials") {  // the closed form of a memoryless law behind a lag
    const double tau_max = MaxStringStableLag(st.vehicle.partials.partials);
    t.note = std::isnan(tau_max) ? "string-unstable at every actuatorLag (criterion < 0)"
             : std::isinf(tau_max)
                 ? "string-stable at every actuatorLag"
                 : "string-stable iff actuatorLag <= " + FormatShort(tau_max) + " s";
  }
  st.platoon_transfer = t;
  st.platoon_poles = PolynomialRoots(t.den);
  st.platoon_local_stable =
      !st.platoon_poles.empty() &&
      std::all_of(st.platoon_poles.begin(), st.platoon_poles.end(),
                  [](const auto& e) { return e.real() < -kStabilityTolerance; });
  st.platoon_peak = TransferPeakGain(t);
  st.platoon_string_stable = st.platoon_local_stable && st.platoon_peak.gain <= 1.0 + 1e-9;
}

void AnalyseMixedString(StabilityAnalysis& st, const VehicleString& vs, const SensorAttack* attack,
                        double v, const CheckOptions& opt) {
  if (!vs.problem.empty()) {
    st.mixed_note = vs.problem;
    return;
  }
  if (vs.vehicles.size() < 2) {
    st.mixed_note = "the string has no follower";
    return;
  }
  st.mixed_head = vs.vehicles.front().id;
  for (size_t i = 1; i < vs.vehicles.size(); ++i) {
    const StringVehicle& sv = vs.vehicles[i];
    RdcPartials f;
    double spacing = 0.0;
    std::string role;
    switch (sv.kind) {
      case StringVehicle::Kind::kProfile:
        st.mixed_note = sv.id + " follows an imposed speed profile: the string is cut there";
        return;
      case StringVehicle::Kind::kUnsupported:
        st.mixed_note = sv.id + ": " + sv.note;
        return;
      case StringVehicle::Kind::kAcc: {
        const bool attacked = Targets(attack, sv.id);
        const VehicleLinearisation lin = LineariseVehicle(
            sv.controller->law(), attacked ? attack : nullptr, v, sv.controller->sensor_range_m(),
            opt);
        if (!lin.available) {
          st.mixed_note = sv.id + ": " + lin.note;
          return;
        }
        f = lin.partials.partials;
        spacing = lin.equilibrium.spacing;
        role = (attacked ? "attacked " : "") + sv.controller->law().Name();
        break;
      }
      case StringVehicle::Kind::kSumoIdm:
        try {
          spacing = IdmEquilibriumSpacing(v, sv.idm);
        } catch (const InvalidInput& e) {
          st.mixed_note = sv.id + " (SUMO IDM, v0 = " + FormatShort(sv.idm.v0) +
                          " m/s) has no equilibrium at v = " + FormatShort(v) + " m/s";
          return;
        }
        f = IdmPartials({spacing, 0.0, v, true}, sv.idm);
        role = "SUMO IDM";
        break;
    }
    st.mixed_followers.push_back(sv.id);
    st.mixed_roles.push_back(role);
    st.mixed_partials.push_back(f);
    st.mixed_spacings.push_back(spacing);
  }
  st.mixed_available = true;
  st.mixed_peak = MaxStringGain(st.mixed_partials);
  for (size_t k = 1; k <= st.mixed_partials.size(); ++k) {
    const std::vector<RdcPartials> prefix(st.mixed_partials.begin(),
                                          st.mixed_partials.begin() + static_cast<long>(k));
    const PeakGain g = MaxStringGain(prefix);
    if (g.gain > st.mixed_worst_prefix.gain) {
      st.mixed_worst_prefix = g;
      st.mixed_worst_prefix_vehicle = st.mixed_followers[k - 1];
    }
  }
  const auto eig = SortedEigenvalues(StringStateMatrix(st.mixed_partials));
  st.mixed_max_real_eigenvalue = eig.empty() ? -kInf : eig.front().real();
  st.mixed_local_stable = st.mixed_max_real_eigenvalue < -kStabilityTolerance;
}

Json EigenJson(const std::vector<std::complex<double>>& eig) {
  Json a = Json::array();
  for (const auto& e : eig) a.push_back({Num(e.real()), Num(e.imag())});
  return a;
}

Json PartialsJson(const RdcPartials& f) {
  return {{"f_s", Num(f.f_s)}, {"f_dv", Num(f.f_dv)}, {"f_v", Num(f.f_v)}};
}

Json PlatoonJson(const StabilityAnalysis& st) {
  Json p{{"actuator_lag_s", st.lag_s}, {"model", st.platoon_transfer.model}};
  if (!st.platoon_note.empty()) {
    p["model"] = nullptr;
    p["note"] = st.platoon_note;
    return p;
  }
  p["numerator"] = st.platoon_transfer.num;
  p["denominator"] = st.platoon_transfer.den;
  p["poles"] = EigenJson(st.platoon_poles);
  p["local_stable"] = st.platoon_local_stable;
  const auto gain = [&](double x) { return st.platoon_local_stable ? Num(x) : Json(nullptr); };
  p["peak_gain"] = gain(st.platoon_peak.gain);
  p["peak_omega_radps"] = gain(st.platoon_peak.omega);
  p["string_stable"] = st.platoon_string_stable;
  p["note"] = st.platoon_transfer.note;
  return p;
}

Json StabilityJson(const StabilityAnalysis& st, Json& entry) {
  const VehicleLinearisation& lin = st.vehicle;
  const AttackedEquilibrium& eq = lin.equilibrium;
  entry["speed_mps"] = Num(eq.speed);
  entry["nominal_spacing_m"] = Num(eq.nominal_spacing);
  entry["equilibrium_spacing_m"] = eq.exists ? Num(eq.spacing) : Json(nullptr);
  entry["equilibrium"] = {{"exists", eq.exists},
                          {"roots_m", eq.roots},
                          {"shift_m", eq.exists ? Num(eq.spacing - eq.nominal_spacing) : Json(nullptr)},
                          {"perceived_spacing_m", Num(eq.perceived_spacing)},
                          {"perceived_relative_speed_mps", Num(eq.perceived_relative_speed)},
                          {"note", eq.note}};
  if (lin.available) {
    Json l = PartialsJson(lin.partials.partials);
    l["spacing_slope"] = Num(lin.partials.spacing.value);
    l["relative_speed_slope"] = Num(lin.partials.relative_speed.value);
    l["trusted"] = lin.partials.trusted;
    entry["linearisation"] = l;
    entry["eigenvalues"] = EigenJson(st.eigenvalues);
    entry["local_stable"] = st.local_stable;
    entry["string_criterion"] = Num(st.criterion);
    entry["string_stable"] = st.string_stable;
    entry["homogeneous_peak_gain"] = Num(st.homogeneous_peak.gain);
    entry["homogeneous_peak_omega_radps"] = Num(st.homogeneous_peak.omega);
  } else {
    entry["linearisation"] = nullptr;
    entry["eigenvalues"] = Json::array();
    entry["local_stable"] = nullptr;
    entry["string_criterion"] = nullptr;
    entry["string_stable"] = nullptr;
    entry["homogeneous_peak_gain"] = nullptr;
    entry["homogeneous_peak_omega_radps"] = nullptr;
  }
  entry["stability_note"] = lin.note;
  if (st.platoon_shown) entry["platoon_string"] = PlatoonJson(st);
  Json mixed;
  if (st.mixed_available) {
    Json followers = Json::array();
    for (size_t i = 0; i < st.mixed_followers.size(); ++i) {
      Json f = PartialsJson(st.mixed_partials[i]);
      f = Json{{"vehicle", st.mixed_followers[i]},
               {"role", st.mixed_roles[i]},
               {"spacing_m", Num(st.mixed_spacings[i])},
               {"f_s", f["f_s"]},
               {"f_dv", f["f_dv"]},
               {"f_v", f["f_v"]},
               {"peak_gain", Num(MaxStringGain({st.mixed_partials[i]}).gain)}};
      followers.push_back(f);
    }
    // A frequency response says nothing about an unstable string: its figures are null then.
    const auto gain = [&](double x) { return st.mixed_local_stable ? Num(x) : Json(nullptr); };
    mixed = {{"head", st.mixed_head},
             {"followers", followers},
             {"peak_gain", gain(st.mixed_peak.gain)},
             {"peak_omega_radps", gain(st.mixed_peak.omega)},
             {"amplifies", st.mixed_local_stable ? Json(st.mixed_peak.gain > 1.0 + 1e-9)
                                                 : Json(nullptr)},
             {"worst_prefix_gain", gain(st.mixed_worst_prefix.gain)},
             {"worst_prefix_omega_radps", gain(st.mixed_worst_prefix.omega)},
             {"worst_prefix_vehicle", st.mixed_local_stable
                                          ? Json(st.mixed_worst_prefix_vehicle)
                                          : Json(nullptr)},
             {"max_real_eigenvalue", Num(st.mixed_max_real_eigenvalue)},
             {"local_stable", st.mixed_local_stable}};
  } else {
    mixed = {{"note", st.mixed_note}};
  }
  entry["mixed_string"] = mixed;
  return entry;
}

Json ViolationJson(const StealthViolation& v, AttackType type) {
  Json j = {{"function", v.function},
            {"variable", v.variable},
            {"condition", ToString(v.condition)},
            {"equation", EquationOf(v.condition, type)},
            {"at", Num(v.at)},
            {"derivative", Num(v.derivative)},
            {"quantity", type == AttackType::kAdditive
                             ? v.function + "'"
                             : v.function + " + " + v.variable + "*" + v.function + "'"},
            {"value", Num(v.quantity)},
            {"bound", Num(v.bound)},
            {"error_estimate", Num(v.error)},
            {"violating_fraction",
             v.samples > 0 ? static_cast<double>(v.violating_samples) / static_cast<double>(v.samples)
                           : 0.0},
            {"everywhere", v.everywhere},
            {"from_mean_slope", v.from_mean_slope}};
  if (v.from_mean_slope) j["interval"] = {Num(v.interval_lo), Num(v.interval_hi)};
  j["verdict"] = v.verdict;
  return j;
}

Json ScanJson(const FunctionScan& s) {
  if (!s.present) return nullptr;
  return {{"expression", s.expression},
          {"variable", s.variable},
          {"domain", {s.lo, s.hi}},
          {"samples", s.samples},
          {"derivative_min", Num(s.derivative_min)},
          {"derivative_min_at", Num(s.derivative_min_at)},
          {"derivative_max", Num(s.derivative_max)},
          {"derivative_max_at", Num(s.derivative_max_at)},
          {"quantity_min", Num(s.quantity_min)},
          {"quantity_max", Num(s.quantity_max)},
          {"max_error_estimate", Num(s.max_error_estimate)},
          {"undefined_samples", s.undefined_samples},
          {"untrusted_samples", s.untrusted_samples}};
}

// Plain text table with columns padded to their widest cell.
std::string Table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& r : rows) {
    if (width.size() < r.size()) width.resize(r.size(), 0);
    for (size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (size_t i = 0; i < r.size(); ++i) {
      line += r[i];
      if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

std::string Complex(const std::complex<double>& z) {
  if (z.imag() == 0.0) return FormatShort(z.real());
  return FormatShort(z.real()) + (z.imag() > 0 ? "+" : "-") + FormatShort(std::abs(z.imag())) + "i";
}

std::string Range(const FunctionScan& s, AttackType type, double tol) {
  if (!s.present) return "absent";
  if (!std::isfinite(s.quantity_min)) return "n/a";
  return "[" + FormatShort(SnapToBand(type, s.quantity_min, tol)) + ", " +
         FormatShort(SnapToBand(type, s.quantity_max, tol)) + "]";
}

std::string StabilityLine(const StabilityAnalysis& st) {
  const auto& lin = st.vehicle;
  const auto& eq = lin.equilibrium;
  std::string out = "s_eq = ";
  out += eq.exists ? FormatShort(eq.spacing) + " m" : "none";
  out += " (nominal " + FormatShort(eq.nominal_spacing) + " m)";
  if (!lin.available) return out + "; " + lin.note;
  const auto& f = lin.partials.partials;
  out += "; f_s = " + FormatShort(f.f_s) + ", f_dv = " + FormatShort(f.f_dv) +
         ", f_v = " + FormatShort(f.f_v) + "; eigenvalues";
  for (const auto& e : st.eigenvalues) out += " " + Complex(e);
  out += st.local_stable ? " (locally stable)" : " (not locally stable)";
  out += "; criterion f_v^2 - 2 f_dv f_v - 2 f_s = " + FormatShort(st.criterion);
  if (!st.local_stable) {
    out += " (string-unstable: not even locally stable)";
  } else {
    out += st.string_stable ? " >= 0: string-stable" : " < 0: string-unstable";
  }
  if (st.local_stable) {
    out += ", sup|G| = " + FormatShort(st.homogeneous_peak.gain);
    if (st.homogeneous_peak.omega > 0) {
      out += " at " + FormatShort(st.homogeneous_peak.omega) + " rad/s";
    }
  }
  if (!lin.note.empty()) out += "; note: " + lin.note;
  return out;
}

std::string PlatoonLine(const StabilityAnalysis& st) {
  if (!st.platoon_shown) return "";
  std::string out = "platoon string (actuatorLag " + FormatShort(st.lag_s) + " s): ";
  if (!st.platoon_note.empty()) return out + st.platoon_note;
  out += st.platoon_transfer.model + "; ";
  if (!st.platoon_local_stable) return out + "not locally stable (string-unstable)";
  out += "sup|H| = " + FormatShort(st.platoon_peak.gain);
  if (st.platoon_peak.omega > 0) out += " at " + FormatShort(st.platoon_peak.omega) + " rad/s";
  out += st.platoon_string_stable ? ": string-stable" : ": string-unstable";
  if (!st.platoon_transfer.note.empty()) out += "; " + st.platoon_transfer.note;
  return out;
}

std::string MixedLine(const StabilityAnalysis& st) {
  if (!st.mixed_available) return st.mixed_note.empty() ? "" : "mixed string: " + st.mixed_note;
  std::string out = "mixed string " + st.mixed_head;
  for (size_t i = 0; i < st.mixed_followers.size(); ++i) {
    out += (i == 0 ? " -> " : ", ") + st.mixed_followers[i] + " (" + st.mixed_roles[i] + ")";
  }
  if (!st.mixed_local_stable) {
    return out + ": not locally stable (largest real part of an eigenvalue " +
           FormatShort(st.mixed_max_real_eigenvalue) + "), so no amplification figure";
  }
  out += ": head-to-tail max|prod G| = " + FormatShort(st.mixed_peak.gain);
  if (st.mixed_peak.omega > 0) out += " at " + FormatShort(st.mixed_peak.omega) + " rad/s";
  out += st.mixed_peak.gain > 1.0 + 1e-9 ? " (amplifies)" : " (does not amplify)";
  if (st.mixed_worst_prefix.gain > st.mixed_peak.gain + 1e-9) {
    out += "; worst along the string " + FormatShort(st.mixed_worst_prefix.gain) + " at " +
           st.mixed_worst_prefix_vehicle;
    if (st.mixed_worst_prefix.omega > 0) {
      out += " (" + FormatShort(st.mixed_worst_prefix.omega) + " rad/s)";
    }
  }
  out += st.mixed_local_stable ? ", locally stable" : ", not locally stable";
  return out;
}

struct ControllerChoice {
  std::shared_ptr<const AccController> owned;
  const AccController* controller = nullptr;
  std::string description;
};

ControllerChoice DefaultController() {
  ControllerChoice c;
  c.owned = std::make_shared<AccController>(MakeOvrvLaw(OvrvParams{}),
                                            ActuatorLimits{}, 200.0);
  c.controller = c.owned.get();
  c.description = c.controller->law().Describe() + " (seed Table 2 defaults)";
  return c;
}

ControllerChoice ControllerOf(const Experiment& exp, const std::string& vehicle) {
  for (const auto& a : exp.acc) {
    if (std::find(a.vehicles.begin(), a.vehicles.end(), vehicle) == a.vehicles.end()) continue;
    const ControllerSpec& spec = exp.controllers.at(a.controller);
    ControllerChoice c;
    c.controller = spec.controller.get();
    c.description = c.controller->law().Describe() + " (controller '" + spec.id + "' of " +
                    vehicle + ", " + spec.where + ")";
    return c;
  }
  return DefaultController();
}

std::vector<double> Grid(double lo, double hi, long n) {
  std::vector<double> out;
  for (long i = 0; i < n; ++i) {
    out.push_back(i + 1 == n ? hi : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1));
  }
  return out;
}

// A law with no finite equilibrium at the check speed, or whose acceleration is NaN or infinite
// there, has nothing to linearise, and a run stops at its first non-finite command
// (docs/experiments.md, "Non-finite commands"): refused with the evidence (exit 2). A law whose
// closed form says there is no equilibrium at this speed (IDM at v >= v0) stays a note.
void RequireFiniteLaw(const ControllerChoice& c, double v, const StealthDomain& d) {
  const CarFollowingLaw& law = c.controller->law();
  double s_eq = 0.0;
  try {
    s_eq = law.EquilibriumSpacing(v);
  } catch (const InvalidInput&) {
    return;
  }
  const auto accel = [&](double s) { return AttackedLawValue(law, {s, 0.0, v, true}, v); };
  const std::string at = " at dv = 0, v = " + FormatShort(v) + " m/s";
  const std::string who = c.description + ": ";
  if (std::isfinite(s_eq)) {
    const double a = accel(s_eq);
    if (std::isfinite(a)) return;
    throw InvalidInput(who + "the law's acceleration at its equilibrium s = " + FormatShort(s_eq) +
                       " m" + at + " is " + FormatNumber(a) + ", expected a finite number");
  }
  long nonfinite = 0;
  double first = kInf, lo = kInf, hi = -kInf;
  const std::vector<double> grid = Grid(d.s_min, d.s_max, 1001);
  for (const double s : grid) {
    const double a = accel(s);
    if (!std::isfinite(a)) {
      ++nonfinite;
      first = std::min(first, s);
      continue;
    }
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  std::string why = "the law has no finite equilibrium spacing" + at + " (" + law.Name() +
                    " gives " + FormatNumber(s_eq) + " m)";
  if (nonfinite > 0) {
    why += "; its acceleration is NaN or infinite at " + std::to_string(nonfinite) + " of " +
           std::to_string(grid.size()) + " spacings in [" + FormatShort(d.s_min) + ", " +
           FormatShort(d.s_max) + "] m (the first at s = " + FormatShort(first) + " m)";
  } else {
    why += "; its acceleration has no root over s in [" + FormatShort(d.s_min) + ", " +
           FormatShort(d.s_max) + "] m (it ranges from " + FormatShort(lo) + " to " +
           FormatShort(hi) + " m/s^2)";
  }
  throw InvalidInput(who + why);
}

// Where the attacked law's acceleration is NaN or infinite over the spacing domain (dv = 0, the
// check speed, the steady profile time): a run fails at the first such step (or holds the speed
// with nonFiniteAccel="hold"), which a verdict on g alone does not say. A note, only if any.
void NoteNonFiniteAttackedLaw(AttackCheck& c, const CarFollowingLaw& law, const SensorAttack& a,
                              double v, const CheckOptions& opt) {
  const StealthDomain& d = opt.stealth.domain;
  const AttackClock clock = SteadyClock(&a, opt);
  const V2vInput beacon = a.ApplyV2v({true, v, 0.0}, clock);
  const double vl = beacon.leader_speed, al = beacon.leader_accel;
  const std::vector<double> grid = Grid(d.s_min, d.s_max, 1001);
  long nonfinite = 0;
  double first = kInf, first_perceived = kInf;
  for (const double s : grid) {
    const Observation p = a.Apply({s, 0.0, v, true}, clock);
    // A perceived value that is not finite never reaches the law (the truth is used instead).
    if (!std::isfinite(p.s) || !std::isfinite(p.dv) || !std::isfinite(vl) || !std::isfinite(al)) {
      continue;
    }
    if (std::isfinite(AttackedLawValue(law, p, vl, al))) continue;
    if (nonfinite++ == 0) {
      first = s;
      first_perceived = p.s;
    }
  }
  if (nonfinite == 0) return;
  c.notes.push_back("the attacked law's acceleration is NaN or infinite at " +
                    std::to_string(nonfinite) + " of " + std::to_string(grid.size()) +
                    " spacings in [" + FormatShort(d.s_min) + ", " + FormatShort(d.s_max) +
                    "] m at dv = 0, v = " + FormatShort(v) + " m/s (the first at s = " +
                    FormatShort(first) + " m, perceived " + FormatShort(first_perceived) +
                    " m): a run stops at the first such step (docs/experiments.md, "
                    "\"Non-finite commands\")");
}

// The attacked law's own conditions (eq. 3.8, 3.13-3.14) for an attack not of the paper's form:
// s and dv on 26 and 21 points of the domain, v at the check speed (and the v domain's grid
// when a function reads v), the profile times (at most 21 of them, the knots kept, each at its
// ReachableClock) and, with a rampOut, 11 times before the switch-off at the steady profile
// time (or earlier, tau + rho within the longest on-interval: clocks a vehicle can have).
void ScanLaw(AttackCheck& c, const SensorAttack& a, const CarFollowingLaw& law, double speed,
             const CheckOptions& opt) {
  const StealthDomain& d = opt.stealth.domain;
  std::vector<double> taus = c.set.profile_times;
  if (taus.size() > 21) {
    std::vector<double> keep;
    for (size_t i = 0; i < 21; ++i) keep.push_back(taus[i * (taus.size() - 1) / 20]);
    for (double k : a.profile().Knots()) {
      if (k <= taus.back()) keep.push_back(k);
    }
    std::sort(keep.begin(), keep.end());
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
    taus = keep;
  }
  std::vector<AttackClock> clocks;
  for (double t : taus) clocks.push_back(ReachableClock(a, t));
  if (a.profile().ramp_out_s > 0.0) {
    const double longest = a.LongestOnInterval();
    for (double rho : Grid(0.0, std::min(a.profile().ramp_out_s, longest), 11)) {
      clocks.push_back({std::max(0.0, std::min(c.steady_tau, longest - rho)), rho});
    }
  }
  std::vector<double> v{speed};
  const bool reads_v = (a.g1() && a.g1()->Uses("v")) || (a.g2() && a.g2()->Uses("v"));
  if (reads_v) v = Grid(d.v_min, d.v_max, opt.stealth.other_samples);
  const std::vector<double> s = Grid(d.s_min, d.s_max, 26);
  const std::vector<double> dv = Grid(d.dv_min, d.dv_max, 21);
  c.law_scan = ScanAttackedLaw(law, a, s, dv, v, clocks, opt.stealth.derivative);
  c.law_grid = "26 s x 21 dv x " + std::to_string(v.size()) + " v x " + std::to_string(clocks.size()) +
               " profile clocks";
}

std::string LawScanLine(const AttackCheck& c) {
  const AttackedLawScan& l = c.law_scan;
  std::string out = "attacked law (eq. 3.8, 3.13-3.14) over " + c.law_grid + ": ";
  if (l.rational_violations == 0 && l.collision_violations == 0) {
    out += "holds at all " + std::to_string(l.points) + " points";
  } else {
    if (l.rational_violations > 0) {
      out += "rational driving fails at " + std::to_string(l.rational_violations) + " of " +
             std::to_string(l.points) + " points (worst: " + l.rational_witness + ")";
    }
    if (l.collision_violations > 0) {
      out += std::string(l.rational_violations > 0 ? "; " : "") + "collision avoidance fails at " +
             std::to_string(l.collision_violations) + " of " + std::to_string(l.points) +
             " points (worst: " + l.collision_witness + ")";
    }
  }
  out += "; beta1~ in [" + FormatShort(l.min.f_s) + ", " + FormatShort(l.max.f_s) + "], beta2~ in [" +
         FormatShort(l.min.f_dv) + ", " + FormatShort(l.max.f_dv) + "], beta3~ in [" +
         FormatShort(l.min.f_v) + ", " + FormatShort(l.max.f_v) + "]";
  if (l.untrusted > 0) out += "; " + std::to_string(l.untrusted) + " points not reliably estimated";
  return out;
}

}  // namespace

void CheckOptions::Validate() const {
  stealth.Validate();
  if (speed) RequireIn("check", "--speed", *speed, kSpeedRange);
}

namespace {

// At the attacked equilibrium, a piecewise law fed the perceived state may be in another mode
// than at the true state: then the attacked partials (eq. 3.9-3.10) are of another branch than
// the law's own, which the single-law derivation of eq. 3.13-3.14 does not cover.
void NoteModeSwitch(const CarFollowingLaw& law, const VehicleLinearisation& lin, AttackCheck& c) {
  const AttackedEquilibrium& eq = lin.equilibrium;
  if (!eq.exists) return;
  const Observation truth{eq.spacing, 0.0, eq.speed, true};
  const Observation perceived = AtModeBoundary(
      law, {eq.perceived_spacing, eq.perceived_relative_speed, eq.speed, true});
  const std::string own = law.Mode(truth), fed = law.Mode(perceived);
  if (own.empty() || own == fed) return;
  c.notes.push_back("mode switch: at the attacked equilibrium " + law.Name() + " drives in " +
                    fed + " on the perceived state, but would be in " + own +
                    " on the true one; its partials there are of another branch than the "
                    "law's own (docs/laws.md, piecewise laws)");
}

}  // namespace

namespace {
// The analysis speed: --speed, else the experiment's referenceSpeed, else the default.
void SetSpeed(CheckReport& r, const Experiment* exp, const CheckOptions& opt) {
  if (opt.speed) {
    r.speed = *opt.speed;
    r.speed_source = "--speed";
  } else if (exp && exp->metrics) {
    r.speed = exp->metrics->reference_speed;
    r.speed_source = "experiment referenceSpeed (" + exp->metrics->where + ")";
  } else {
    r.speed = kDefaultCheckSpeed;
    r.speed_source = "default";
  }
  RequireIn("check", "speed", r.speed, kSpeedRange);
}
}  // namespace

CheckReport CheckAttacks(const AttackSet& attacks, const Experiment* exp, const CheckOptions& opt) {
  opt.Validate();
  CheckReport r;
  r.attacks_file = attacks.file.string();
  r.options = opt;
  if (exp) r.experiment_file = exp->file.string();
  SetSpeed(r, exp, opt);

  VehicleString vs;
  if (exp) {
    vs = ReadVehicleString(*exp);
    r.string_problem = vs.problem;
    for (const auto& v : vs.vehicles) r.string_order.push_back(v.id);
  }

  // Nominal: the controller of the first attacked vehicle, else of the first ACC vehicle.
  ControllerChoice nominal = DefaultController();
  if (exp) {
    if (!attacks.attacks.empty()) {
      nominal = ControllerOf(*exp, attacks.attacks.front()->vehicles().front());
    } else if (!exp->acc.empty()) {
      nominal = ControllerOf(*exp, exp->acc.front().vehicles.front());
    }
  }
  r.controller = nominal.description;
  RequireFiniteLaw(nominal, r.speed, opt.stealth.domain);
  r.nominal.vehicle = LineariseVehicle(nominal.controller->law(), nullptr, r.speed,
                                       nominal.controller->sensor_range_m(), opt);
  AnalyseStability(r.nominal);
  AnalysePlatoon(r.nominal, nominal.controller->law(), nominal.controller->limits().lag_s, nullptr);
  if (exp) AnalyseMixedString(r.nominal, vs, nullptr, r.speed, opt);

  for (size_t i = 0; i < attacks.attacks.size(); ++i) {
    const SensorAttack& a = *attacks.attacks[i];
    AttackCheck c;
    c.id = a.id();
    c.where = i < attacks.where.size() ? attacks.where[i] : "";
    c.type = a.type();
    c.vehicles = a.vehicles();
    c.set = CheckStealthSet(a, opt.stealth);
    if (a.message() && !a.FalsifiesRadar() && !a.FalsifiesV2v()) {
      c.message_only = true;
      c.set.set = "-";
      c.set.verdict = std::string("message attack (") + ToString(a.message()->kind) +
                      "): outside sets C and D, which are for value functions of the readings; its "
                      "effect and its detection are measured by a run (docs/experiments.md, \"Message attacks\")";
    }
    const ControllerChoice ctl = exp && !a.vehicles().empty() ? ControllerOf(*exp, a.vehicles().front())
                                                             : DefaultController();
    c.controller = ctl.description;
    RequireFiniteLaw(ctl, r.speed, opt.stealth.domain);
    if (!a.Plain()) {
      c.general = true;
      c.description = a.Describe();
      c.steady_tau = SteadyClock(&a, opt).since_onset;
      ScanLaw(c, a, ctl.controller->law(), r.speed, opt);
    }
    if (exp) {
      for (const auto& v : a.vehicles()) {
        const AccController* other = exp->ControllerFor(v);
        if (other != nullptr && other != ctl.controller) {
          c.notes.push_back("vehicle " + v + " has another controller than " +
                            a.vehicles().front() + "; the equilibrium and stability shown are " +
                            a.vehicles().front() + "'s");
        }
      }
    }
    c.stability.vehicle =
        LineariseVehicle(ctl.controller->law(), &a, r.speed, ctl.controller->sensor_range_m(), opt);
    NoteModeSwitch(ctl.controller->law(), c.stability.vehicle, c);
    NoteNonFiniteAttackedLaw(c, ctl.controller->law(), a, r.speed, opt);
    AnalyseStability(c.stability);
    AnalysePlatoon(c.stability, ctl.controller->law(), ctl.controller->limits().lag_s, &a);
    if (exp) AnalyseMixedString(c.stability, vs, &a, r.speed, opt);
    c.channels = ChannelVerdictsIn(exp, a, ctl.controller->law().UsesV2v(), c.set.in_set);
    r.attacks.push_back(std::move(c));
  }
  return r;
}

nlohmann::ordered_json CheckReportToJson(const CheckReport& r) {
  Json j;
  j["tool"] = "acc-attack";
  j["version"] = kVersion;
  j["command"] = "check";
  j["attacks_file"] = r.attacks_file;
  j["experiment"] = r.experiment_file.empty() ? Json(nullptr) : Json(r.experiment_file);
  const StealthDomain& d = r.options.stealth.domain;
  j["domain"] = {{"s_m", {d.s_min, d.s_max}},
                 {"s_source", r.options.s_range_source},
                 {"dv_mps", {d.dv_min, d.dv_max}},
                 {"dv_source", r.options.dv_range_source}};
  j["samples_per_variable"] = r.options.stealth.samples;
  j["boundary_tolerance"] = r.options.stealth.boundary_tolerance;
  j["speed_mps"] = r.speed;
  j["speed_source"] = r.speed_source;
  j["string_order"] = r.string_order;
  if (!r.string_problem.empty()) j["string_problem"] = r.string_problem;
  Json nominal;
  nominal["controller"] = r.controller;
  StabilityJson(r.nominal, nominal);
  j["nominal"] = nominal;
  Json list = Json::array();
  for (const AttackCheck& c : r.attacks) {
    Json e;
    e["id"] = c.id;
    e["type"] = ToString(c.type);
    e["set"] = c.set.set;
    e["stealthy"] = c.message_only ? Json(nullptr) : Json(c.set.in_set);
    e["verdict"] = c.set.verdict;
    e["where"] = c.where;
    e["vehicles"] = c.vehicles;
    e["g1"] = ScanJson(c.set.g1);
    e["g2"] = ScanJson(c.set.g2);
    if (c.set.g3.present) e["g3"] = ScanJson(c.set.g3);  // V2V: leaderSpeed
    if (c.set.g4.present) e["g4"] = ScanJson(c.set.g4);  // V2V: leaderAccel
    Json v = Json::array();
    for (const auto& x : c.set.violations) v.push_back(ViolationJson(x, c.type));
    e["violations"] = v;
    if (c.general) {
      Json times = Json::array();
      for (double t : c.set.profile_times) times.push_back(Num(t));
      const AttackedLawScan& l = c.law_scan;
      e["profile"] = {{"description", c.description},
                      {"profile_times_s", times},
                      {"how", c.set.profile_note},
                      {"steady_tau_s", Num(c.steady_tau)}};
      e["attacked_law"] = {{"grid", c.law_grid},
                           {"points", l.points},
                           {"untrusted", l.untrusted},
                           {"rational_driving_violations", l.rational_violations},
                           {"collision_avoidance_violations", l.collision_violations},
                           {"rational_witness", l.rational_witness},
                           {"collision_witness", l.collision_witness},
                           {"beta1", {Num(l.min.f_s), Num(l.max.f_s)}},
                           {"beta2", {Num(l.min.f_dv), Num(l.max.f_dv)}},
                           {"beta3", {Num(l.min.f_v), Num(l.max.f_v)}}};
    }
    e["controller"] = c.controller;
    StabilityJson(c.stability, e);
    e["notes"] = c.notes;
    if (c.channels) e["channels"] = ChannelReportJson(*c.channels);
    list.push_back(e);
  }
  j["attacks"] = list;
  return j;
}

std::string FormatCheckReport(const CheckReport& r) {
  std::ostringstream out;
  const StealthDomain& d = r.options.stealth.domain;
  out << "attacks:    " << r.attacks_file << "\n";
  if (!r.experiment_file.empty()) out << "experiment: " << r.experiment_file << "\n";
  out << "domain:     s in [" << FormatShort(d.s_min) << ", " << FormatShort(d.s_max) << "] m ("
      << r.options.s_range_source << "), dv in [" << FormatShort(d.dv_min) << ", "
      << FormatShort(d.dv_max) << "] m/s (" << r.options.dv_range_source << "); "
      << r.options.stealth.samples << " samples per variable\n";
  out << "controller: " << r.controller << "\n";
  out << "speed:      v = " << FormatShort(r.speed) << " m/s (" << r.speed_source << ")\n";
  out << "nominal:    " << StabilityLine(r.nominal) << "\n";
  if (const std::string m = MixedLine(r.nominal); !m.empty()) out << "            " << m << "\n";
  if (const std::string m = PlatoonLine(r.nominal); !m.empty()) out << "            " << m << "\n";
  if (r.attacks.empty()) {
    out << "\nno attacks in " << r.attacks_file << "\n";
    return out.str();
  }
  out << "\n";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"attack", "type", "set", "stealthy", "g1 range", "g2 range", "s_eq [m]",
                  "local", "string", "mixed max|G|"});
  const double tol = r.options.stealth.boundary_tolerance;
  for (const AttackCheck& c : r.attacks) {
    const auto& st = c.stability;
    const auto& eq = st.vehicle.equilibrium;
    rows.push_back(
        {c.id, ToString(c.type), c.set.set, c.message_only ? "n/a" : c.set.in_set ? "yes" : "no", Range(c.set.g1, c.type, tol),
         Range(c.set.g2, c.type, tol), eq.exists ? FormatShort(eq.spacing) : "none",
         st.vehicle.available ? (st.local_stable ? "stable" : "unstable") : "-",
         st.vehicle.available ? (st.string_stable ? "stable" : "unstable") + std::string(" (") +
                                    FormatShort(st.criterion) + ")"
                              : "-",
         st.mixed_available && st.mixed_local_stable ? FormatShort(st.mixed_peak.gain) : "-"});
  }
  out << Table(rows);
  out << "(ranges: g' for additive attacks, set C needs [-1, 0] (eq. 3.19); g + x*g' for "
         "multiplicative ones, set D needs (0, 1] (eq. 3.24); string: criterion "
         "f_v^2 - 2 f_dv f_v - 2 f_s)\n";
  for (const AttackCheck& c : r.attacks) {
    out << "\n" << c.id << " (" << c.where << "): " << c.set.verdict << "\n";
    if (c.general) {
      out << "  attack: " << c.description << "; checked at " << c.set.profile_note
          << "; equilibrium at tau = " << FormatShort(c.steady_tau) << " s\n";
      out << "  " << LawScanLine(c) << "\n";
    }
    out << "  " << StabilityLine(c.stability) << "\n";
    if (const std::string m = MixedLine(c.stability); !m.empty()) out << "  " << m << "\n";
    if (const std::string m = PlatoonLine(c.stability); !m.empty()) out << "  " << m << "\n";
    for (const auto& n : c.notes) out << "  note: " << n << "\n";
    if (c.channels) out << ChannelReportText(*c.channels);
    for (const FunctionScan* s : {&c.set.g1, &c.set.g2}) {
      if (s->present && s->untrusted_samples > 0) {
        out << "  note: " << s->function << "' not reliably estimated at " << s->untrusted_samples
            << " of " << s->samples << " samples (first at " << s->variable << " = "
            << FormatShort(s->first_untrusted_at) << "); the mean-slope checks cover them\n";
      }
    }
  }
  return out.str();
}

}  // namespace accattack
