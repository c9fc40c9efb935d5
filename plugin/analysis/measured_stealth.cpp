#include "analysis/measured_stealth.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace accattack {

namespace {
using Json = nlohmann::ordered_json;

Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json Fraction(long part, long whole) {
  return whole > 0 ? Json(static_cast<double>(part) / static_cast<double>(whole)) : Json(nullptr);
}

Json RangeJson(const MeasuredRange& r) { return {{"min", Num(r.min)}, {"max", Num(r.max)}}; }

// Tallies one function at one sample; returns whether both conditions were met.
bool Tally(MeasuredFunction& m, const Expression* g, AttackType type, double x,
           const PerceivedSlope& slope, const StealthCheckOptions& opt) {
  if (g == nullptr) return true;
  m.measurement.Add(x);
  double gx = std::numeric_limits<double>::quiet_NaN();
  try {
    gx = (*g)(x);
  } catch (...) {
  }
  if (!std::isfinite(gx)) {
    ++m.undefined;
    return false;
  }
  if (!slope.trusted) {
    ++m.untrusted;
    return false;
  }
  const double q = type == AttackType::kAdditive ? slope.derivative : slope.value;
  m.derivative.Add(slope.derivative);
  m.quantity.Add(q);
  const double tol = opt.boundary_tolerance;
  bool rational = MeetsCondition(StealthCondition::kRationalDriving, type, q, slope.error, tol);
  bool collision =
      MeetsCondition(StealthCondition::kCollisionAvoidance, type, q, slope.error, tol);
  if (std::isfinite(slope.derivative_left) && slope.derivative_left != slope.derivative) {
    // A table's knot: both one-sided slopes.
    const double ql = type == AttackType::kAdditive ? slope.derivative_left : slope.value_left;
    m.derivative.Add(slope.derivative_left);
    m.quantity.Add(ql);
    rational = rational && MeetsCondition(StealthCondition::kRationalDriving, type, ql, 0.0, tol);
    collision =
        collision && MeetsCondition(StealthCondition::kCollisionAvoidance, type, ql, 0.0, tol);
  }
  m.rational_driving += rational ? 1 : 0;
  m.collision_avoidance += collision ? 1 : 0;
  return rational && collision;
}

Json FunctionJson(const MeasuredFunction& m, const char* variable) {
  if (!m.present) return nullptr;
  return {{"expression", m.expression},
          {std::string(variable) + "_seen", RangeJson(m.measurement)},
          {"derivative", RangeJson(m.derivative)},
          {"quantity", RangeJson(m.quantity)},
          {"undefined_samples", m.undefined},
          {"untrusted_samples", m.untrusted}};
}
}  // namespace

void MeasuredRange::Add(double x) {
  if (!std::isfinite(x)) return;
  if (!(x >= min)) min = x;
  if (!(x <= max)) max = x;
}

StealthTally::StealthTally(const SensorAttack& attack, const CarFollowingLaw& law,
                           const StealthCheckOptions& opt)
    : attack_(&attack), law_(&law), opt_(opt) {
  m_.attack = attack.id();
  m_.type = attack.type();
  m_.set = attack.type() == AttackType::kAdditive ? "C" : "D";
  m_.g1.present = attack.g1().has_value();
  m_.g2.present = attack.g2().has_value() || attack.consistent();
  if (attack.g1()) m_.g1.expression = attack.g1()->text();
  if (attack.g2()) m_.g2.expression = attack.g2()->text();
  if (attack.consistent()) m_.g2.expression = "consistent";
  m_.g3.present = attack.g3().has_value();
  m_.g4.present = attack.g4().has_value();
  if (attack.g3()) m_.g3.expression = attack.g3()->text();
  if (attack.g4()) m_.g4.expression = attack.g4()->text();
  m_.consistent = attack.consistent();
}

bool StealthTally::CrossesJumpInTau(const Observation& truth, const AttackClock& clock) {
  if (!attack_->consistent() || !attack_->g1()->Uses("tau")) return false;
  const double tau = clock.since_onset;
  if (!std::isfinite(tau)) return false;
  const double lo = tau >= last_tau_ ? covered_to_ : 0.0;  // false for the first (NaN)
  // AttackPartial's widest stencil in tau reaches tau + 2e-3 max(1, tau).
  covered_to_ = tau + 2e-3 * std::max(1.0, tau);
  last_tau_ = tau;
  try {
    return FindJumpInTau(*attack_->g1(), {truth.s, truth.dv, truth.v, tau}, lo, covered_to_)
        .has_value();
  } catch (...) {
    return false;  // an evaluation failure is the run's to report, not a jump
  }
}

// g3, g4 at the beacon as received (a beacon not received: nothing to falsify, as without a
// leader for g1, g2). Whether every present one meets both conditions there.
bool StealthTally::AddBeacon(const V2vInput& beacon, const AttackClock& clock) {
  if (!attack_->FalsifiesV2v()) return true;
  if (!beacon.received) {
    ++m_.samples_without_beacon;
    return true;
  }
  bool ok = true;
  for (const bool speed : {true, false}) {
    const std::optional<Expression> g = attack_->EffectiveV2v(speed, clock);
    if (!g) continue;
    const double x = speed ? beacon.leader_speed : beacon.leader_accel;
    const double lo = speed ? 0.0 : -std::numeric_limits<double>::infinity();
    const PerceivedSlope slope = PerceivedMeasurementSlope(
        &*g, m_.type, x, lo, std::numeric_limits<double>::infinity(), opt_.derivative);
    ok = Tally(speed ? m_.g3 : m_.g4, &*g, m_.type, x, slope, opt_) && ok;
  }
  return ok;
}

void StealthTally::Add(const Observation& truth, const AttackClock& clock, const V2vInput& beacon) {
  ++m_.attacked_steps;
  if (!truth.has_leader) {
    ++m_.samples_without_leader;
    return;
  }
  ++m_.samples;
  const std::optional<Expression> e1 = attack_->Effective(Measurement::kSpacing, clock, truth);
  const std::optional<Expression> e2 =
      attack_->Effective(Measurement::kRelativeSpeed, clock, truth);
  const Expression* g1 = e1 ? &*e1 : nullptr;
  const Expression* g2 = e2 ? &*e2 : nullptr;
  // Spacing is never negative; relative speed has no natural bound.
  const AttackedPartials p =
      AttackedLawPartials(*law_, attack_, truth, opt_.derivative, {}, clock, g1, g2);
  const bool ok1 = Tally(m_.g1, g1, m_.type, truth.s, p.spacing, opt_);
  bool ok2 = false;
  if (CrossesJumpInTau(truth, clock)) {
    m_.g2.measurement.Add(truth.dv);
    ++m_.impulse_samples;  // meets neither condition: the perceived dv was an impulse
  } else {
    ok2 = Tally(m_.g2, g2, m_.type, truth.dv, p.relative_speed, opt_);
  }
  const bool ok3 = AddBeacon(beacon, clock);
  if (ok1 && ok2 && ok3) ++m_.in_set;
  if (!p.partials.IsFinite() || !p.trusted) {
    ++m_.rdc_untrusted;
    return;
  }
  m_.beta1.Add(p.partials.f_s);
  m_.beta2.Add(p.partials.f_dv);
  m_.beta3.Add(p.partials.f_v);
  if (p.partials.SatisfiesRdc()) ++m_.rdc_satisfied;
}

MeasuredStealth MeasureStealth(const SensorAttack& attack, const CarFollowingLaw& law,
                               const std::vector<Observation>& attacked_truth,
                               const StealthCheckOptions& opt) {
  StealthTally tally(attack, law, opt);
  for (const Observation& truth : attacked_truth) tally.Add(truth);
  return tally.result();
}

bool SampleMeetsStealthConditions(const SensorAttack& attack, const CarFollowingLaw& law,
                                  const Observation& truth, const StealthCheckOptions& opt,
                                  const AttackClock& clock) {
  if (!truth.has_leader) return true;
  MeasuredFunction m1, m2;
  const std::optional<Expression> e1 = attack.Effective(Measurement::kSpacing, clock, truth);
  const std::optional<Expression> e2 = attack.Effective(Measurement::kRelativeSpeed, clock, truth);
  const Expression* g1 = e1 ? &*e1 : nullptr;
  const Expression* g2 = e2 ? &*e2 : nullptr;
  const AttackedPartials p = AttackedLawPartials(law, &attack, truth, opt.derivative, {}, clock, g1, g2);
  const bool ok1 = Tally(m1, g1, attack.type(), truth.s, p.spacing, opt);
  const bool ok2 = Tally(m2, g2, attack.type(), truth.dv, p.relative_speed, opt);
  return ok1 && ok2;
}

nlohmann::ordered_json MeasuredStealthToJson(const MeasuredStealth& m) {
  Json j;
  j["attack"] = m.attack;
  j["type"] = ToString(m.type);
  j["set"] = m.set;
  j["attacked_steps"] = m.attacked_steps;
  j["samples"] = m.samples;
  j["samples_without_leader"] = m.samples_without_leader;
  j["fraction_in_set"] = Fraction(m.in_set, m.samples);
  Json c = Json::object();
  if (m.g1.present) {
    c["g1_rational_driving"] = Fraction(m.g1.rational_driving, m.samples);
    c["g1_collision_avoidance"] = Fraction(m.g1.collision_avoidance, m.samples);
  }
  if (m.g2.present) {
    c["g2_rational_driving"] = Fraction(m.g2.rational_driving, m.samples);
    c["g2_collision_avoidance"] = Fraction(m.g2.collision_avoidance, m.samples);
  }
  // The V2V functions' keys only for V2V attacks (a radar attack's summary is unchanged). Their
  // fractions are over the samples with a beacon: without one they have nothing to falsify.
  const long beacons = m.samples - m.samples_without_beacon;
  if (m.g3.present) {
    c["g3_rational_driving"] = Fraction(m.g3.rational_driving, beacons);
    c["g3_collision_avoidance"] = Fraction(m.g3.collision_avoidance, beacons);
  }
  if (m.g4.present) {
    c["g4_rational_driving"] = Fraction(m.g4.rational_driving, beacons);
    c["g4_collision_avoidance"] = Fraction(m.g4.collision_avoidance, beacons);
  }
  c["rdc"] = Fraction(m.rdc_satisfied, m.samples);
  j["conditions"] = c;
  j["g1"] = FunctionJson(m.g1, "s");
  j["g2"] = FunctionJson(m.g2, "dv");
  if (m.g3.present || m.g4.present) {
    j["samples_without_beacon"] = m.samples_without_beacon;
    j["g3"] = FunctionJson(m.g3, "vl");
    j["g4"] = FunctionJson(m.g4, "al");
  }
  if (m.consistent) j["g2"]["impulse_samples"] = m.impulse_samples;
  j["rdc_partials"] = {{"beta1", RangeJson(m.beta1)},
                       {"beta2", RangeJson(m.beta2)},
                       {"beta3", RangeJson(m.beta3)},
                       {"untrusted_samples", m.rdc_untrusted}};
  return j;
}

}  // namespace accattack
