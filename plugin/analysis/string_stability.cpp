#include "analysis/string_stability.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "io/sumo_scenario.h"
#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

std::complex<double> SpeedTransfer(const RdcPartials& f, double omega) {
  const std::complex<double> p(0.0, omega);
  if (f.f_s == 0.0) {
    // G = f_dv p / (p (p + f_dv - f_v)): cancel the common p so that omega = 0 is defined.
    return f.f_dv / (p + f.f_dv - f.f_v);
  }
  return (f.f_dv * p + f.f_s) / (p * p + (f.f_dv - f.f_v) * p + f.f_s);
}

double StringStabilityCriterion(const RdcPartials& f) {
  return f.f_v * f.f_v - 2.0 * f.f_dv * f.f_v - 2.0 * f.f_s;
}

PeakGain HomogeneousPeakGain(const RdcPartials& f) {
  const double a = f.f_s;
  const double b = f.f_dv * f.f_dv;
  const double c = (f.f_dv - f.f_v) * (f.f_dv - f.f_v);
  const auto gain2 = [&](double x) { return (a * a + b * x) / ((a - x) * (a - x) + c * x); };
  if (a == 0.0) return {c > 0.0 ? std::sqrt(b / c) : std::numeric_limits<double>::infinity(), 0.0};
  const double k = StringStabilityCriterion(f);
  if (k >= 0.0) return {1.0, 0.0};
  // d|G|^2/dx = 0  <=>  b x^2 + 2 a^2 x + a^2 k = 0, one positive root when k < 0.
  const double x = b > 0.0 ? (-a * a + std::abs(a) * std::sqrt(a * a - b * k)) / b : -k / 2.0;
  return {std::sqrt(gain2(x)), std::sqrt(x)};
}

Eigen::MatrixXd StringStateMatrix(const std::vector<RdcPartials>& followers) {
  const Eigen::Index n = static_cast<Eigen::Index>(followers.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const RdcPartials& f = followers[static_cast<size_t>(i)];
    const Eigen::Index s = 2 * i, v = 2 * i + 1;
    a(s, v) = -1.0;
    a(v, s) = f.f_s;
    a(v, v) = f.f_v - f.f_dv;
    if (i > 0) {
      a(s, v - 2) = 1.0;      // + dv of the leader
      a(v, v - 2) = f.f_dv;
    }
  }
  return a;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a) {
  std::vector<std::complex<double>> out;
  if (a.rows() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw SimulationError("Eigen could not compute the eigenvalues of the linearised string");
  }
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    out.push_back(solver.eigenvalues()(i));
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return out;
}

PeakGain MaxStringGain(const std::vector<RdcPartials>& followers, double omega_min,
                       double omega_max, int points) {
  const auto gain = [&](double omega) {
    std::complex<double> g = 1.0;
    for (const auto& f : followers) g *= SpeedTransfer(f, omega);
    return std::abs(g);
  };
  PeakGain best{gain(0.0), 0.0};
  if (followers.empty()) return best;
  points = std::max(points, 3);
  const double lmin = std::log(omega_min), lmax = std::log(omega_max);
  std::vector<double> g(static_cast<size_t>(points));
  int arg = 0;
  for (int i = 0; i < points; ++i) {
    g[i] = gain(std::exp(lmin + (lmax - lmin) * i / (points - 1)));
    if (g[i] > g[arg]) arg = i;
  }
  double a = lmin + (lmax - lmin) * std::max(0, arg - 1) / (points - 1);
  double b = lmin + (lmax - lmin) * std::min(points - 1, arg + 1) / (points - 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double gc = gain(std::exp(c)), gd = gain(std::exp(d));
  for (int it = 0; it < 100 && b - a > 1e-12; ++it) {
    if (gc >= gd) {
      b = d;
      d = c;
      gd = gc;
      c = b - phi * (b - a);
      gc = gain(std::exp(c));
    } else {
      a = c;
      c = d;
      gc = gd;
      d = a + phi * (b - a);
      gd = gain(std::exp(d));
    }
  }
  const double refined = gc >= gd ? c : d;
  const double g_refined = std::max(gc, gd);
  const double g_grid = g[arg];
  const double omega_grid = std::exp(lmin + (lmax - lmin) * arg / (points - 1));
  if (g_refined >= g_grid && g_refined > best.gain) best = {g_refined, std::exp(refined)};
  if (g_grid > best.gain) best = {g_grid, omega_grid};
  return best;
}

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
      out.problem = v.where + ": vehicle '" + v.id +
                    "' has no numeric departPos: the string order cannot be inferred";
      return out;
    }
    if (depart_of(v) != depart_of(first) || v.route_edges.empty() || first.route_edges.empty() ||
        v.route_edges.front() != first.route_edges.front()) {
      out.problem = v.where + ": vehicle '" + v.id + "' departs at another time or on another " +
                    "edge than '" + first.id + "': the string order cannot be inferred";
      return out;
    }
    entries.push_back({&v, *pos});
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.pos > b.pos; });

  std::optional<XmlFile> net;
  for (const Entry& e : entries) {
    const SumoVehicle& v = *e.vehicle;
    StringVehicle sv;
    sv.id = v.id;
    if (exp.ProfileFor(v.id) != nullptr) {
      sv.kind = StringVehicle::Kind::kProfile;
      sv.source = "profile (" + exp.ProfileFor(v.id)->where + ")";
    } else if (const AccController* ctl = exp.ControllerFor(v.id)) {
      sv.kind = StringVehicle::Kind::kAcc;
      sv.controller = ctl;
      for (const auto& a : exp.acc) {
        if (std::find(a.vehicles.begin(), a.vehicles.end(), v.id) != a.vehicles.end()) {
          sv.controller_id = a.controller;
        }
      }
      sv.source = "controller '" + sv.controller_id + "' (" + ctl->law().Name() + ")";
    } else {
      const auto t = sc.vtypes.find(v.type);
      if (t == sc.vtypes.end()) {
        sv.kind = StringVehicle::Kind::kUnsupported;
        sv.note = "vType '" + v.type + "' is SUMO's default (Krauss): only IDM can be linearised";
      } else {
        const auto& at = t->second.attributes;
        const auto model = at.find("carFollowModel");
        if (model == at.end() || model->second != "IDM") {
          sv.kind = StringVehicle::Kind::kUnsupported;
          sv.note = t->second.where + ": vType '" + v.type + "' uses carFollowModel '" +
                    (model == at.end() ? std::string("Krauss") : model->second) +
                    "': only IDM can be linearised";
        } else {
          sv.kind = StringVehicle::Kind::kSumoIdm;
          sv.source = "vType '" + v.type + "' (" + t->second.where + ")";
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
            sv.note = t->second.where + ": " + err.what();
          }
        }
      }
    }
    out.vehicles.push_back(std::move(sv));
  }
  return out;
}

}  // namespace accattack
