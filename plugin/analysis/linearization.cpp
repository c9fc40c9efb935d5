#include "analysis/linearization.h"

#include <algorithm>
#include <cmath>

#include "analysis/stealth_set.h"
#include "model/expression_law.h"
#include "model/laws.h"
#include "util/error.h"

namespace accattack {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBisections = 200;

double EvalOrThrow(const Expression& g, double x) {
  try {
    return g(x);
  } catch (const InvalidInput&) {
    throw;
  } catch (...) {
    throw InvalidInput("evaluating '" + g.text() + "' at " + g.variable() + " = " +
                       FormatNumber(x) + " failed");
  }
}
}  // namespace

bool RdcPartials::IsFinite() const {
  return std::isfinite(f_s) && std::isfinite(f_dv) && std::isfinite(f_v);
}

RdcPartials OvrvPartials(const OvrvParams& p) { return {p.k1, p.k2, -p.k1 * p.tau}; }

RdcPartials IdmPartials(const Observation& obs, const IdmParams& p) {
  RdcPartials out;
  const double free_dv = -p.a * p.delta * std::pow(obs.v / p.v0, p.delta - 1.0) / p.v0;
  if (!obs.has_leader) {
    out.f_v = free_dv;
    return out;
  }
  const double root_ab = 2.0 * std::sqrt(p.a * p.b);
  const double z = obs.v * p.T - obs.v * obs.dv / root_ab;  // the argument of max{0, .}, eq. 3.5
  const double s_star = p.s0 + std::max(0.0, z);
  const double ds_star_ddv = z > 0.0 ? -obs.v / root_ab : 0.0;
  const double ds_star_dv = z > 0.0 ? p.T - obs.dv / root_ab : 0.0;
  const double s = obs.s;
  out.f_s = 2.0 * p.a * s_star * s_star / (s * s * s);
  out.f_dv = -2.0 * p.a * s_star / (s * s) * ds_star_ddv;
  out.f_v = free_dv - 2.0 * p.a * s_star / (s * s) * ds_star_dv;
  return out;
}

RdcPartials LawPartials(const CarFollowingLaw& law, const Observation& obs) {
  if (const auto* ovrv = dynamic_cast<const OvrvLaw*>(&law)) {
    if (!obs.has_leader) return {0.0, 0.0, -ovrv->params().cruise_gain};
    return OvrvPartials(ovrv->params());
  }
  if (const auto* idm = dynamic_cast<const IdmLaw*>(&law)) return IdmPartials(obs, idm->params());
  auto rdc = [](const CfPartials& d) { return RdcPartials{d.f_s, d.f_dv, d.f_v}; };
  // Modal laws at an observation: the mode of a following vehicle (gap-law memory), radar only.
  if (const auto* acc = dynamic_cast<const SumoAccLaw*>(&law)) {
    return rdc(SumoAccPartials(obs, SumoAccState{true}, acc->params()));
  }
  if (const auto* cacc = dynamic_cast<const SumoCaccLaw*>(&law)) {
    return rdc(SumoCaccPartials(obs, V2vInput{}, SumoCaccState{true}, cacc->params()));
  }
  if (const auto* lin = dynamic_cast<const LinearLaw*>(&law)) {
    return rdc(LinearPartials(obs, lin->params()));
  }
  if (const auto* ex = dynamic_cast<const ExpressionLaw*>(&law)) return rdc(ex->Partials(obs).value);
  throw InvalidInput("no RDC partials for the car-following law " + law.Name());
}

double PerceivedMeasurement(const Expression* g, AttackType type, double x) {
  if (g == nullptr) return x;
  const double gx = EvalOrThrow(*g, x);
  return type == AttackType::kAdditive ? x + gx : x * gx;
}

PerceivedSlope PerceivedMeasurementSlope(const Expression* g, AttackType type, double x, double lo,
                                         double hi, const DerivativeOptions& opt) {
  PerceivedSlope out;
  if (g == nullptr) {
    out.value = 1.0;
    out.derivative = 0.0;
    out.error = 0.0;
    out.trusted = true;
    return out;
  }
  const ScalarFunction f = [g](double y) { return EvalOrThrow(*g, y); };
  const DerivativeEstimate d = Differentiate(f, x, lo, hi, opt);
  out.derivative = d.value;
  if (type == AttackType::kAdditive) {
    out.value = 1.0 + d.value;
    out.error = d.error;
  } else {
    const double gx = EvalOrThrow(*g, x);
    out.value = gx + x * d.value;
    out.error = std::abs(x) * d.error;
  }
  out.trusted = d.trusted && std::isfinite(out.value);
  return out;
}

AttackedPartials AttackedLawPartials(const CarFollowingLaw& law, const SensorAttack* attack,
                                     const Observation& truth, const DerivativeOptions& opt,
                                     const MeasurementDomains& domains) {
  AttackedPartials out;
  out.perceived = truth;
  const AttackType type = attack ? attack->type() : AttackType::kAdditive;
  const Expression* g1 = attack && attack->g1() ? &*attack->g1() : nullptr;
  const Expression* g2 = attack && attack->g2() ? &*attack->g2() : nullptr;
  if (!truth.has_leader) {
    // Without a leader the attack has nothing to falsify (SensorAttack::Falsify).
    g1 = nullptr;
    g2 = nullptr;
  }
  out.perceived.s = PerceivedMeasurement(g1, type, truth.s);
  out.perceived.dv = PerceivedMeasurement(g2, type, truth.dv);
  out.spacing = PerceivedMeasurementSlope(g1, type, truth.s, domains.s_lo, domains.s_hi, opt);
  out.relative_speed =
      PerceivedMeasurementSlope(g2, type, truth.dv, domains.dv_lo, domains.dv_hi, opt);
  if (!std::isfinite(out.perceived.s) || !std::isfinite(out.perceived.dv)) {
    out.partials = {kNaN, kNaN, kNaN};
    return out;
  }
  const RdcPartials base = LawPartials(law, out.perceived);
  out.partials.f_s = base.f_s * out.spacing.value;
  out.partials.f_dv = base.f_dv * out.relative_speed.value;
  out.partials.f_v = base.f_v;
  out.trusted = out.spacing.trusted && out.relative_speed.trusted && out.partials.IsFinite();
  return out;
}

AttackedEquilibrium FindAttackedEquilibrium(const CarFollowingLaw& law, const SensorAttack* attack,
                                            double v, double s_lo, double s_hi, long samples) {
  AttackedEquilibrium eq;
  eq.speed = v;
  try {
    eq.nominal_spacing = law.EquilibriumSpacing(v);
  } catch (const InvalidInput& e) {
    eq.note = std::string("no nominal equilibrium: ") + e.what();
  }
  const AttackType type = attack ? attack->type() : AttackType::kAdditive;
  const Expression* g1 = attack && attack->g1() ? &*attack->g1() : nullptr;
  const Expression* g2 = attack && attack->g2() ? &*attack->g2() : nullptr;
  eq.perceived_relative_speed = PerceivedMeasurement(g2, type, 0.0);
  if (!std::isfinite(eq.perceived_relative_speed)) {
    eq.note = "no equilibrium: the perceived relative speed at dv = 0 is not finite (g2(0) = " +
              FormatNumber(g2 ? EvalOrThrow(*g2, 0.0) : 0.0) + ")";
    return eq;
  }
  const auto h = [&](double s) {
    const double ps = PerceivedMeasurement(g1, type, s);
    if (!std::isfinite(ps)) return kNaN;
    return law.Accel({ps, eq.perceived_relative_speed, v, true});
  };
  samples = std::max(samples, 3L);
  std::vector<double> xs(static_cast<size_t>(samples));
  std::vector<double> hs(xs.size());
  for (long i = 0; i < samples; ++i) {
    xs[i] = i + 1 == samples ? s_hi
                             : s_lo + (s_hi - s_lo) * static_cast<double>(i) /
                                          static_cast<double>(samples - 1);
    hs[i] = h(xs[i]);
  }
  for (long i = 0; i < samples; ++i) {
    if (hs[i] == 0.0) {
      eq.roots.push_back(xs[i]);
      continue;
    }
    if (i + 1 == samples || !std::isfinite(hs[i]) || !std::isfinite(hs[i + 1]) ||
        hs[i + 1] == 0.0 || (hs[i] > 0.0) == (hs[i + 1] > 0.0)) {
      continue;
    }
    double a = xs[i], b = xs[i + 1], ha = hs[i];
    for (int it = 0; it < kBisections && b - a > 1e-13 * std::max(1.0, std::abs(a)); ++it) {
      const double c = 0.5 * (a + b);
      const double hc = h(c);
      if (!std::isfinite(hc)) break;
      if ((hc > 0.0) == (ha > 0.0)) {
        a = c;
        ha = hc;
      } else {
        b = c;
      }
    }
    const double root = 0.5 * (a + b);
    // A sign change across a pole or a jump is not an equilibrium.
    const double scale = std::max(std::abs(hs[i]), std::abs(hs[i + 1]));
    if (std::abs(h(root)) <= 1e-6 * scale + 1e-12) eq.roots.push_back(root);
  }
  const std::string domain = "[" + FormatShort(s_lo) + ", " + FormatShort(s_hi) + "] m";
  if (eq.roots.empty()) {
    std::string why = "no equilibrium spacing in s " + domain + " at v = " + FormatShort(v) +
                      " m/s";
    if (std::isfinite(eq.nominal_spacing)) {
      why += " (nominal " + FormatShort(eq.nominal_spacing) + " m)";
    }
    // A hint only: g is evaluated outside the domain, coarsely, up to 100 times its upper end.
    if (s_hi > 0.0) {
      const long hint_samples = 100001;
      double prev_s = s_hi, prev_h = h(s_hi);
      for (long i = 1; i < hint_samples; ++i) {
        const double s = s_hi * std::pow(100.0, static_cast<double>(i) / (hint_samples - 1));
        const double hs_now = h(s);
        if (std::isfinite(prev_h) && std::isfinite(hs_now) && (prev_h > 0.0) != (hs_now > 0.0)) {
          why += "; F(s, 0, v) = 0 near s = " + FormatShort(0.5 * (prev_s + s)) +
                 " m, outside the domain (widen it with --s-range)";
          break;
        }
        prev_s = s;
        prev_h = hs_now;
      }
    }
    eq.note = eq.note.empty() ? why : eq.note + "; " + why;
    return eq;
  }
  eq.exists = true;
  const double target = std::isfinite(eq.nominal_spacing) ? eq.nominal_spacing : s_lo;
  eq.spacing = *std::min_element(eq.roots.begin(), eq.roots.end(), [&](double x, double y) {
    return std::abs(x - target) < std::abs(y - target);
  });
  eq.perceived_spacing = PerceivedMeasurement(g1, type, eq.spacing);
  if (eq.roots.size() > 1) {
    eq.note = std::to_string(eq.roots.size()) + " equilibrium spacings in s " + domain +
              "; the one nearest the nominal is analysed";
  }
  return eq;
}

}  // namespace accattack
