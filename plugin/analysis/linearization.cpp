#include "analysis/linearization.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include "analysis/stealth_set.h"
#include "util/error.h"

namespace accattack {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBisections = 200;

double EvalOrThrow(const Expression& g, double x) {
  try {
    return g(x);
  } catch (const std::exception&) {
    throw;  // its own type and message (a Python callable's error names its exception, issue 28)
  } catch (...) {
    throw InvalidInput("evaluating '" + g.text() + "' at " + g.variable() + " = " +
                       FormatNumber(x) + " failed");
  }
}
}  // namespace

CfPartials CooperativeLawPartials(const CarFollowingLaw& law, const Observation& obs, double vl) {
  return law.LineariseCooperative(obs, vl);
}

double AttackedLawValue(const CarFollowingLaw& law, const Observation& perceived, double vl,
                        double al) {
  if (!law.UsesV2v()) return law.Accel(perceived);
  // A law that reads its platoon leader's beacon (PATH, Flatbed) gets the one of a string
  // cruising at the vehicle's own speed (the equilibria check looks for), not attacked.
  const V2vInput head{perceived.has_leader && law.ReadsBeaconsOf(LinkTopology::kPlatoonLeader),
                      perceived.v, 0.0};
  return law.Step({perceived, 0.0, V2vInput{perceived.has_leader, vl, al}, head}, nullptr);
}

Observation AtModeBoundary(const CarFollowingLaw& law, Observation obs) {
  if (!obs.has_leader) return obs;
  const double e = law.ModeBoundaryError(obs);
  if (std::isfinite(e) && std::abs(e) < kModeBoundaryTolerance) obs.s += 1e-9 - e;
  return obs;
}

RdcPartials LawPartials(const CarFollowingLaw& law, const Observation& at) {
  return law.Linearise(AtModeBoundary(law, at));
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
    out.derivative_left = out.derivative;
    out.value_left = out.value;
    return out;
  }
  const auto value_of = [&](double derivative) {
    return type == AttackType::kAdditive ? 1.0 + derivative : EvalOrThrow(*g, x) + x * derivative;
  };
  if (const PiecewiseLinear* t = g->table()) {  // exact one-sided slopes
    out.derivative = t->Slope(x, +1);
    out.derivative_left = t->Slope(x, -1);
    out.value = value_of(out.derivative);
    out.value_left = value_of(out.derivative_left);
    out.error = 0.0;
    out.trusted = std::isfinite(out.value) && std::isfinite(out.value_left);
    return out;
  }
  const std::optional<double> exact =
      x >= lo && x <= hi ? g->ExactDerivative(x) : std::nullopt;  // outside: untrusted, as before
  if (exact && std::isfinite(*exact)) {
    // Exact (symbolic, or given with the function): no differences, no error.
    out.derivative = *exact;
    out.value = value_of(*exact);
    out.error = 0.0;
    out.trusted = std::isfinite(out.value);
    out.derivative_left = out.derivative;
    out.value_left = out.value;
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
  out.derivative_left = out.derivative;
  out.value_left = out.value;
  return out;
}

namespace {

// d P / d x of one perceived measurement (P = Apply(...).s or .dv) in one true variable x,
// the others at `truth`, by Ridders' differences; trusted flag through `trusted`.
double CrossPartial(const SensorAttack& attack, const AttackClock& clock, const Observation& truth,
                    bool spacing_out, const char* variable, const DerivativeOptions& opt,
                    bool& trusted) {
  const std::string var = variable;
  const ScalarFunction f = [&](double x) {
    Observation o = truth;
    if (var == "s") o.s = x;
    if (var == "dv") o.dv = x;
    if (var == "v") o.v = x;
    const Observation p = attack.Apply(o, clock);
    return spacing_out ? p.s : p.dv;
  };
  const double x = var == "s" ? truth.s : var == "dv" ? truth.dv : truth.v;
  const double lo = var == "dv" ? -std::numeric_limits<double>::infinity() : 0.0;
  const DerivativeEstimate d =
      Differentiate(f, x, lo, std::numeric_limits<double>::infinity(), opt);
  trusted = trusted && d.trusted;
  return d.value;
}

// d P / d y of a weighted perceived measurement P = x + w (x + g - x) or x + w (x g - x) in a
// variable y other than x: w g_y (additive), w x g_y (multiplicative); 0 when g is absent or
// does not read y. False when g reads y and has no finite exact partial there.
bool WeightedCross(const std::optional<Expression>& g, AttackType type, double x,
                   const AttackPoint& p, double w, const char* y, double& out) {
  out = 0.0;
  if (!g || !g->Uses(y)) return true;
  const Expression* d = g->Partial(y);
  if (d == nullptr) return false;
  const double gy = d->At(p);
  out = w * (type == AttackType::kAdditive ? gy : x * gy);
  return std::isfinite(out);
}

// A partial of g's partial, 0 when either does not read the variable; false without one.
bool SecondPartial(const Expression& g, const char* a, const char* b, const AttackPoint& p, double& out) {
  out = 0.0;
  if (!g.Uses(a)) return true;
  const Expression* d = g.Partial(a);
  if (d == nullptr) return false;
  if (!d->Uses(b)) return true;
  const Expression* dd = d->Partial(b);
  if (dd == nullptr) return false;
  out = dd->At(p);
  return std::isfinite(out);
}

// The cross terms of AttackedLawPartials in closed form from the exact partials of g1, g2
// (Expression::Partial): for the consistent pair P2 = dv + w' A + w (A_s dv + A_tau) with
// A = g1(s, tau), dP2/ds = w' A_s + w (A_ss dv + A_taus) and the others 0; else the weighted
// functions' partials. False (the caller differentiates numerically) when one is missing.
bool ExactCrossTerms(const SensorAttack& attack, const AttackClock& clock, const Observation& truth,
                     AttackedPartials& out) {
  // Ridders' differences are taken in s, v >= 0 only (untrusted outside): kept there as before.
  if (!(truth.s >= 0.0 && truth.v >= 0.0)) return false;
  const AttackPoint p{truth.s, truth.dv, truth.v, clock.since_onset};
  const TimeProfile& profile = attack.profile();
  const double w = profile.Weight(clock);
  if (attack.consistent()) {
    const Expression& a = *attack.g1();
    double a_s = 0.0, a_ss = 0.0, a_taus = 0.0;
    if (a.Uses("s")) {
      const Expression* d = a.Partial("s");
      if (d == nullptr) return false;
      a_s = d->At(p);
    }
    if (!SecondPartial(a, "s", "s", p, a_ss) || !SecondPartial(a, "tau", "s", p, a_taus)) return false;
    out.p1_dv = out.p1_v = out.p2_v = 0.0;
    out.p2_s = profile.Rate(clock) * a_s + w * (a_ss * truth.dv + a_taus);
    return std::isfinite(out.p2_s);
  }
  const AttackType type = attack.type();
  return WeightedCross(attack.g1(), type, truth.s, p, w, "dv", out.p1_dv) &&
         WeightedCross(attack.g1(), type, truth.s, p, w, "v", out.p1_v) &&
         WeightedCross(attack.g2(), type, truth.dv, p, w, "s", out.p2_s) &&
         WeightedCross(attack.g2(), type, truth.dv, p, w, "v", out.p2_v);
}

}  // namespace

AttackedPartials AttackedLawPartials(const CarFollowingLaw& law, const SensorAttack* attack,
                                     const Observation& truth, const DerivativeOptions& opt,
                                     const MeasurementDomains& domains, const AttackClock& clock) {
  std::optional<Expression> e1, e2;
  if (attack != nullptr && truth.has_leader) {
    // Without a leader the attack has nothing to falsify (SensorAttack::Falsify).
    e1 = attack->Effective(Measurement::kSpacing, clock, truth);
    e2 = attack->Effective(Measurement::kRelativeSpeed, clock, truth);
  }
  return AttackedLawPartials(law, attack, truth, opt, domains, clock, e1 ? &*e1 : nullptr,
                             e2 ? &*e2 : nullptr);
}

AttackedPartials AttackedLawPartials(const CarFollowingLaw& law, const SensorAttack* attack,
                                     const Observation& truth, const DerivativeOptions& opt,
                                     const MeasurementDomains& domains, const AttackClock& clock,
                                     const Expression* g1, const Expression* g2) {
  AttackedPartials out;
  out.perceived = truth;
  const AttackType type = attack ? attack->type() : AttackType::kAdditive;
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
  if (attack != nullptr && truth.has_leader && attack->CrossCoupled()) {
    bool trusted = true;
    if (!ExactCrossTerms(*attack, clock, truth, out)) {  // a table, code or no symbolic form
      out.p1_dv = CrossPartial(*attack, clock, truth, true, "dv", opt, trusted);
      out.p1_v = CrossPartial(*attack, clock, truth, true, "v", opt, trusted);
      out.p2_s = CrossPartial(*attack, clock, truth, false, "s", opt, trusted);
      out.p2_v = CrossPartial(*attack, clock, truth, false, "v", opt, trusted);
    }
    out.partials.f_s = base.f_s * out.spacing.value + base.f_dv * out.p2_s;
    out.partials.f_dv = base.f_s * out.p1_dv + base.f_dv * out.relative_speed.value;
    out.partials.f_v = base.f_v + base.f_s * out.p1_v + base.f_dv * out.p2_v;
    out.trusted = trusted && out.spacing.trusted && out.relative_speed.trusted &&
                  out.partials.IsFinite();
    return out;
  }
  if (law.UsesV2v() && truth.has_leader) {
    // A cooperative law reads the leader's speed from the beacon, v_l = v + dv (true), falsified
    // by g3 (leaderSpeed): F_dv = f_dv P2' + f_vl P3', F_v = f_v + f_vl P3' (docs/laws.md, "V2V").
    const Expression* g3 = attack != nullptr && attack->g3() ? &*attack->g3() : nullptr;
    const double vl = truth.v + truth.dv;
    const PerceivedSlope p3 = PerceivedMeasurementSlope(g3, type, vl, 0.0, 100.0, opt);
    const CfPartials cf = CooperativeLawPartials(law, AtModeBoundary(law, out.perceived),
                                                 PerceivedMeasurement(g3, type, vl));
    out.partials.f_s = cf.f_s * out.spacing.value;
    out.partials.f_dv = cf.f_dv * out.relative_speed.value + cf.f_vl * p3.value;
    out.partials.f_v = cf.f_v + cf.f_vl * p3.value;
    out.trusted = out.spacing.trusted && out.relative_speed.trusted && p3.trusted &&
                  out.partials.IsFinite();
    return out;
  }
  out.partials.f_s = base.f_s * out.spacing.value;
  out.partials.f_dv = base.f_dv * out.relative_speed.value;
  out.partials.f_v = base.f_v;
  out.trusted = out.spacing.trusted && out.relative_speed.trusted && out.partials.IsFinite();
  return out;
}

namespace {

using SpacingFunction = std::function<double(double)>;

// Every root of h on [s_lo, s_hi]: exact zeros of a sample grid, and sign changes between
// neighbouring samples refined by bisection (a sign change across a pole or jump is dropped).
std::vector<double> FindSpacingRoots(const SpacingFunction& h, double s_lo, double s_hi,
                                     long samples) {
  std::vector<double> roots;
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
      roots.push_back(xs[i]);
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
    if (std::abs(h(root)) <= 1e-6 * scale + 1e-12) roots.push_back(root);
  }
  return roots;
}

// Why no root was found in the domain, with a hint where one lies outside it.
std::string NoEquilibriumNote(const SpacingFunction& h, double v, double s_hi,
                              double nominal_spacing, const std::string& domain) {
  std::string why = "no equilibrium spacing in s " + domain + " at v = " + FormatShort(v) +
                    " m/s";
  if (std::isfinite(nominal_spacing)) {
    why += " (nominal " + FormatShort(nominal_spacing) + " m)";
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
  return why;
}

}  // namespace

AttackedEquilibrium FindAttackedEquilibrium(const CarFollowingLaw& law, const SensorAttack* attack,
                                            double v, double s_lo, double s_hi, long samples,
                                            const AttackClock& clock) {
  AttackedEquilibrium eq;
  eq.speed = v;
  try {
    eq.nominal_spacing = law.EquilibriumSpacing(v);
  } catch (const InvalidInput& e) {
    eq.note = std::string("no nominal equilibrium: ") + e.what();
  }
  const AttackType type = attack ? attack->type() : AttackType::kAdditive;
  // An attack of the paper's form at every instant keeps the closed form P2(0); any other is
  // applied as a whole at (s, 0, v) and its clock.
  const bool general = attack != nullptr && !attack->Plain();
  std::optional<Expression> e1, e2;
  if (attack != nullptr && !general) {
    e1 = attack->Effective(Measurement::kSpacing, clock, {});
    e2 = attack->Effective(Measurement::kRelativeSpeed, clock, {});
  }
  const Expression* g1 = e1 ? &*e1 : nullptr;
  const Expression* g2 = e2 ? &*e2 : nullptr;
  const auto perceived_at = [&](double s) {
    return attack->Apply({s, 0.0, v, true}, clock);
  };
  eq.perceived_relative_speed =
      general ? perceived_at(0.5 * (s_lo + s_hi)).dv : PerceivedMeasurement(g2, type, 0.0);
  if (!std::isfinite(eq.perceived_relative_speed)) {
    eq.note = "no equilibrium: the perceived relative speed at dv = 0 is not finite (g2(0) = " +
              FormatNumber(g2 ? EvalOrThrow(*g2, 0.0) : 0.0) + ")";
    return eq;
  }
  // At equilibrium dv = 0 and the leader cruises: a cooperative law's beacon says v_l = v
  // (falsified by g3) and a_l = 0 (falsified by g4: an additive g4(0) offset moves it).
  const Expression* g3 = attack != nullptr && attack->g3() ? &*attack->g3() : nullptr;
  const Expression* g4 = attack != nullptr && attack->g4() ? &*attack->g4() : nullptr;
  const double beacon_vl = PerceivedMeasurement(g3, type, v);
  const double beacon_al = PerceivedMeasurement(g4, type, 0.0);
  const SpacingFunction h = [&](double s) {
    if (general) {
      const Observation p = perceived_at(s);
      if (!std::isfinite(p.s) || !std::isfinite(p.dv)) return kNaN;
      return AttackedLawValue(law, p, beacon_vl, beacon_al);
    }
    const double ps = PerceivedMeasurement(g1, type, s);
    if (!std::isfinite(ps)) return kNaN;
    return AttackedLawValue(law, {ps, eq.perceived_relative_speed, v, true}, beacon_vl,
                            beacon_al);
  };
  eq.roots = FindSpacingRoots(h, s_lo, s_hi, samples);
  const std::string domain = "[" + FormatShort(s_lo) + ", " + FormatShort(s_hi) + "] m";
  if (eq.roots.empty()) {
    const std::string why = NoEquilibriumNote(h, v, s_hi, eq.nominal_spacing, domain);
    eq.note = eq.note.empty() ? why : eq.note + "; " + why;
    return eq;
  }
  eq.exists = true;
  const double target = std::isfinite(eq.nominal_spacing) ? eq.nominal_spacing : s_lo;
  eq.spacing = *std::min_element(eq.roots.begin(), eq.roots.end(), [&](double x, double y) {
    return std::abs(x - target) < std::abs(y - target);
  });
  if (general) {
    const Observation p = perceived_at(eq.spacing);
    eq.perceived_spacing = p.s;
    eq.perceived_relative_speed = p.dv;
  } else {
    eq.perceived_spacing = PerceivedMeasurement(g1, type, eq.spacing);
  }
  if (eq.roots.size() > 1) {
    eq.note = std::to_string(eq.roots.size()) + " equilibrium spacings in s " + domain +
              "; the one nearest the nominal is analysed";
  }
  return eq;
}

}  // namespace accattack

namespace accattack {

namespace {
std::string PointText(const Observation& o, const AttackClock& c) {
  std::ostringstream ss;
  ss << "s = " << FormatShort(o.s) << " m, dv = " << FormatShort(o.dv) << " m/s, v = "
     << FormatShort(o.v) << " m/s, tau = " << FormatShort(c.since_onset) << " s";
  if (std::isfinite(c.until_off)) ss << ", rho = " << FormatShort(c.until_off) << " s";
  return ss.str();
}
}  // namespace

AttackedLawScan ScanAttackedLaw(const CarFollowingLaw& law, const SensorAttack& attack,
                                const std::vector<double>& s, const std::vector<double>& dv,
                                const std::vector<double>& v,
                                const std::vector<AttackClock>& clocks,
                                const DerivativeOptions& opt) {
  AttackedLawScan out;
  const double inf = std::numeric_limits<double>::infinity();
  out.min = {inf, inf, inf};
  out.max = {-inf, -inf, -inf};
  double worst_rational = 0.0, worst_collision = 0.0;
  for (const AttackClock& c : clocks) {
    for (double si : s) {
      for (double dvi : dv) {
        for (double vi : v) {
          const Observation truth{si, dvi, vi, true};
          const AttackedPartials p = AttackedLawPartials(law, &attack, truth, opt, {}, c);
          if (!p.trusted || !p.partials.IsFinite()) {
            ++out.untrusted;
            continue;
          }
          ++out.points;
          const RdcPartials& b = p.partials;
          out.min = {std::min(out.min.f_s, b.f_s), std::min(out.min.f_dv, b.f_dv),
                     std::min(out.min.f_v, b.f_v)};
          out.max = {std::max(out.max.f_s, b.f_s), std::max(out.max.f_dv, b.f_dv),
                     std::max(out.max.f_v, b.f_v)};
          const RdcPartials own = LawPartials(law, p.perceived);
          // Relative to the law's own partials: how far below 0 / above the nominal.
          const double tol = 1e-9;
          const double r1 = own.f_s > 0 ? -b.f_s / own.f_s : -b.f_s;
          const double r2 = own.f_dv > 0 ? -b.f_dv / own.f_dv : -b.f_dv;
          const double r3 = own.f_v < 0 ? b.f_v / -own.f_v : b.f_v;
          const double rational = std::max({r1, r2, r3});
          if (rational > tol) {  // relaxed to >= as eq. 3.19 relaxes eq. 3.12
            ++out.rational_violations;
            if (out.rational_violations == 1 || rational > worst_rational) {
              worst_rational = rational;
              out.rational_witness =
                  "beta1~ = " + FormatShort(b.f_s) + ", beta2~ = " + FormatShort(b.f_dv) +
                  ", beta3~ = " + FormatShort(b.f_v) + " at " + PointText(truth, c);
            }
          }
          const double c1 = own.f_s > 0 ? b.f_s / own.f_s - 1.0 : 0.0;
          const double c2 = own.f_dv > 0 ? b.f_dv / own.f_dv - 1.0 : 0.0;
          const double collision = std::max(c1, c2);
          if (collision > tol) {
            ++out.collision_violations;
            if (out.collision_violations == 1 || collision > worst_collision) {
              worst_collision = collision;
              out.collision_witness = "beta1~ = " + FormatShort(b.f_s) + " (beta1 " +
                                      FormatShort(own.f_s) + "), beta2~ = " + FormatShort(b.f_dv) +
                                      " (beta2 " + FormatShort(own.f_dv) + ") at " +
                                      PointText(truth, c);
            }
          }
        }
      }
    }
  }
  return out;
}

}  // namespace accattack
