#include "attack/sensor_attack.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace accattack {

const char* ToString(AttackType type) {
  return type == AttackType::kAdditive ? "additive" : "multiplicative";
}

SensorAttack::SensorAttack(std::string id, AttackType type, std::optional<Expression> g1,
                           std::optional<Expression> g2, TimeWindow window,
                           std::vector<std::string> vehicles)
    : id_(std::move(id)),
      type_(type),
      g1_(std::move(g1)),
      g2_(std::move(g2)),
      window_(window),
      vehicles_(std::move(vehicles)) {}

namespace {
double Falsified(AttackType type, const std::optional<Expression>& g, double x) {
  if (!g) return x;
  const double gx = (*g)(x);
  return type == AttackType::kAdditive ? x + gx : x * gx;
}

// x + g or x g at a point, then weighted: x + w (falsified - x), exactly the falsified value at w = 1.
double Weighted(AttackType type, const Expression& g, double x, const AttackPoint& p, double w) {
  const double gx = g.At(p);
  const double f = type == AttackType::kAdditive ? x + gx : x * gx;
  return w == 1.0 ? f : x + w * (f - x);
}

// The effective function of the paper's form at weight w: w g (additive), 1 + w (g - 1).
double EffectiveValue(AttackType type, double g, double w) {
  if (w == 1.0) return g;
  return type == AttackType::kAdditive ? w * g : 1.0 + w * (g - 1.0);
}

}  // namespace

double AttackPartial(const Expression& g, const std::string& variable, const AttackPoint& p,
                     int side) {
  if (!g.Uses(variable)) return 0.0;
  if (const PiecewiseLinear* t = g.table()) return t->Slope(PointValue(p, variable), side);
  if (const Expression* d = g.Partial(variable)) {
    // The exact partial; where it is not finite (abs at 0, sqrt at 0) the differences below.
    const double exact = d->At(p);
    if (std::isfinite(exact)) return exact;
  }
  const double x = PointValue(p, variable);
  // Central differences with steps h and h/2, extrapolated (Richardson): error O(h^4), and a
  // step large enough that rounding stays near 1e-13 of g.
  const double h = 1e-3 * std::max(1.0, std::abs(x));
  const auto at = [&](double y) { return g.At(WithValue(p, variable, y)); };
  const bool nonnegative = variable == "s" || variable == "tau";
  if (nonnegative && x - h < 0.0) {  // one-sided, second order, extrapolated likewise
    const auto forward = [&](double k) { return (-3.0 * at(x) + 4.0 * at(x + k) - at(x + 2.0 * k)) / (2.0 * k); };
    return (4.0 * forward(0.5 * h) - forward(h)) / 3.0;
  }
  const auto central = [&](double k) { return (at(x + k) - at(x - k)) / (2.0 * k); };
  return (4.0 * central(0.5 * h) - central(h)) / 3.0;
}

namespace {

// Sample times are sums of steps and drift by rounding (50 + 10 x 0.1 = 50.99999999999999): a
// time within this of a period's start or of its on-phase's end counts as on that boundary
// [s]. Far below SUMO's time resolution (1 ms), so no real sample is moved.
constexpr double kScheduleTolerance_s = 1e-9;

// The start of the period of `p` that holds t, counted from the window's begin.
double PeriodStart(const TimeWindow& w, const PeriodicSchedule& p, double t) {
  return w.begin + std::floor((t - w.begin + kScheduleTolerance_s) / p.period) * p.period;
}

}  // namespace

bool SensorAttack::ActiveAt(double t) const {
  if (!window_.Contains(t)) return false;
  if (std::holds_alternative<FixedSchedule>(schedule_)) return true;
  if (const auto* p = std::get_if<PeriodicSchedule>(&schedule_)) {
    // On for [start, start + duty period): a sample on either boundary counts as on it.
    return t - PeriodStart(window_, *p, t) < p->duty * p->period - kScheduleTolerance_s;
  }
  return false;  // decided per vehicle (AttackActivation)
}

AttackClock SensorAttack::ClockAt(double t) const {
  if (const auto* p = std::get_if<PeriodicSchedule>(&schedule_)) {
    const double start = PeriodStart(window_, *p, t);
    return {std::max(0.0, t - start), std::min(start + p->duty * p->period, window_.end) - t};
  }
  return {std::max(0.0, t - window_.begin), window_.end - t};
}

double SensorAttack::LongestOnInterval() const {
  const double window = window_.end - window_.begin;
  if (const auto* p = std::get_if<PeriodicSchedule>(&schedule_)) return std::min(window, p->duty * p->period);
  if (const auto* tr = std::get_if<TriggeredSchedule>(&schedule_)) return std::min(window, tr->duration_s);
  return window;  // fixed: the window; random: an on-period may last until the window's end
}

Observation SensorAttack::Falsify(double t, const Observation& truth) const {
  if (!ActiveAt(t)) return truth;
  return Apply(truth, ClockAt(t));
}

bool SensorAttack::Plain() const {
  return !consistent_ && profile_.Identity() && (!g1_ || g1_->OwnVariableOnly()) &&
         (!g2_ || g2_->OwnVariableOnly());
}

bool SensorAttack::TimeVarying() const {
  return !profile_.Identity() || (g1_ && g1_->Uses("tau")) || (g2_ && g2_->Uses("tau"));
}

std::vector<std::string> SensorAttack::OtherVariables(Measurement which) const {
  std::vector<std::string> out;
  const bool spacing = which == Measurement::kSpacing;
  const std::optional<Expression>& g = spacing ? g1_ : g2_;
  const std::string other = spacing ? "dv" : "s";
  if (!spacing && consistent_) return {"s"};  // A(s) and its slope: G2 varies with s
  if (g && g->Uses(other)) out.push_back(other);
  if (g && g->Uses("v")) out.push_back("v");
  return out;
}

bool SensorAttack::CrossCoupled() const {
  return !OtherVariables(Measurement::kSpacing).empty() ||
         !OtherVariables(Measurement::kRelativeSpeed).empty();
}

void SensorAttack::SetProfile(TimeProfile p) {
  p.Validate();
  profile_ = std::move(p);
}

void SensorAttack::SetConsistent(bool on) {
  if (on) {
    if (type_ != AttackType::kAdditive) {
      throw InvalidInput("relativeSpeed=\"consistent\" needs an additive attack (a multiplicative "
                         "one's relative speed dv g2(dv) cannot follow the spacing's derivative)");
    }
    if (!g1_) throw InvalidInput("relativeSpeed=\"consistent\" needs a spacing function g1 to follow");
    if (g1_->Uses("dv") || g1_->Uses("v")) {
      throw InvalidInput("relativeSpeed=\"consistent\": g1 = " + g1_->text() +
                         " reads dv or v, whose time derivatives (accelerations) the attacker does "
                         "not measure; the consistent pair needs g1(s, tau)");
    }
    g2_.reset();
  }
  consistent_ = on;
}

double SensorAttack::ConsistentRelativeSpeed(const Observation& sensed,
                                             const AttackClock& clock) const {
  const AttackPoint p{sensed.s, sensed.dv, sensed.v, clock.since_onset};
  const double w = profile_.Weight(clock);
  const double rate = profile_.Rate(clock);
  const int side = sensed.dv >= 0.0 ? +1 : -1;  // where s goes next
  const double a = g1_->At(p);
  const double a_s = AttackPartial(*g1_, "s", p, side);
  const double a_tau = AttackPartial(*g1_, "tau", p, +1);
  return sensed.dv + rate * a + w * (a_s * sensed.dv + a_tau);
}

Observation SensorAttack::Apply(const Observation& sensed, const AttackClock& clock) const {
  if (!sensed.has_leader) return sensed;
  Observation perceived = sensed;
  if (Plain()) {
    perceived.s = Falsified(type_, g1_, sensed.s);
    perceived.dv = Falsified(type_, g2_, sensed.dv);
    return perceived;
  }
  const AttackPoint p{sensed.s, sensed.dv, sensed.v, clock.since_onset};
  const double w = profile_.Weight(clock);
  if (g1_) perceived.s = Weighted(type_, *g1_, sensed.s, p, w);
  if (consistent_) {
    perceived.dv = ConsistentRelativeSpeed(sensed, clock);
  } else if (g2_) {
    perceived.dv = Weighted(type_, *g2_, sensed.dv, p, w);
  }
  return perceived;
}

void SensorAttack::SetConsistentBeacon(bool speed, bool accel) {
  if ((speed || accel) && !consistent_ && !g2_) {
    throw InvalidInput(std::string(speed ? "leaderSpeed" : "leaderAccel") +
                       "=\"consistent\" follows the radar's relative-speed injection, and this "
                       "attack falsifies no relative speed: give relativeSpeed, "
                       "relativeSpeedTable or relativeSpeed=\"consistent\"");
  }
  if ((speed || accel) && message_) {
    throw InvalidInput(std::string(speed ? "leaderSpeed" : "leaderAccel") +
                       "=\"consistent\" with message=: a consistent beacon carries the radar's "
                       "injection at its send time, which a message attack's delay, replay or "
                       "freeze would detach from it; use one");
  }
  beacon_speed_consistent_ = speed;
  beacon_accel_consistent_ = accel;
}

double SensorAttack::RelativeSpeedInjection(const Observation& sensed,
                                            const AttackClock& clock) const {
  if (!sensed.has_leader) return 0.0;
  return Apply(sensed, clock).dv - sensed.dv;
}

double SensorAttack::InjectionRate(const Observation& sensed, const AttackClock& clock,
                                   double own_accel, double leader_accel) const {
  if (!sensed.has_leader) return 0.0;
  constexpr double h = 1e-3;  // [s]
  const auto at = [&](double d) {
    Observation o = sensed;
    o.s += sensed.dv * d;
    o.dv += (leader_accel - own_accel) * d;
    o.v += own_accel * d;
    const AttackClock c{clock.since_onset + d, clock.until_off - d};
    return RelativeSpeedInjection(o, c);
  };
  if (clock.since_onset < 2.0 * h) {  // one-sided, second order: w may not be defined before 0
    return (-3.0 * at(0.0) + 4.0 * at(h) - at(2.0 * h)) / (2.0 * h);
  }
  return (at(h) - at(-h)) / (2.0 * h);
}

void SensorAttack::SetV2v(std::optional<Expression> g3, std::optional<Expression> g4) {
  g3_ = std::move(g3);
  g4_ = std::move(g4);
}

V2vInput SensorAttack::ApplyV2v(const V2vInput& received, const AttackClock& clock) const {
  if (!received.received || !FalsifiesV2v()) return received;
  V2vInput out = received;
  AttackPoint p;
  p.tau = clock.since_onset;
  p.vl = received.leader_speed;
  p.al = received.leader_accel;
  const double w = profile_.Weight(clock);
  if (g3_) out.leader_speed = Weighted(type_, *g3_, received.leader_speed, p, w);
  if (g4_) out.leader_accel = Weighted(type_, *g4_, received.leader_accel, p, w);
  return out;
}

std::optional<Expression> SensorAttack::EffectiveV2v(bool leader_speed,
                                                     const AttackClock& clock) const {
  const std::optional<Expression>& g = leader_speed ? g3_ : g4_;
  if (!g) return std::nullopt;
  const Expression* gp = &*g;
  const double w = profile_.Weight(clock);
  const AttackType type = type_;
  const double tau = clock.since_onset;
  return Expression::FromFunction(
      [gp, w, type, tau, leader_speed](double x) {
        AttackPoint p;
        p.tau = tau;
        (leader_speed ? p.vl : p.al) = x;
        return EffectiveValue(type, gp->At(p), w);
      },
      gp->text(), leader_speed ? "vl" : "al");
}

std::optional<Expression> SensorAttack::Effective(Measurement which, const AttackClock& clock,
                                                  const Observation& at) const {
  const bool spacing = which == Measurement::kSpacing;
  const std::string var = spacing ? "s" : "dv";
  const double w = profile_.Weight(clock);
  const AttackPoint base{at.s, at.dv, at.v, clock.since_onset};
  if (!spacing && consistent_) {
    const double rate = profile_.Rate(clock);
    const Expression* g1 = &*g1_;
    const double a = g1->At(base);
    const double a_tau = AttackPartial(*g1, "tau", base, +1);
    const double right = AttackPartial(*g1, "s", base, +1);
    const double left = AttackPartial(*g1, "s", base, -1);
    // G2(dv) = w' A + w (A_s dv + A_tau): linear in dv, the slope side following the motion.
    return Expression::FromFunction(
        [=](double dv) { return rate * a + w * ((dv >= 0.0 ? right : left) * dv + a_tau); },
        "consistent(" + g1->text() + ")", "dv",
        [=](double dv) { return w * (dv >= 0.0 ? right : left); });
  }
  const std::optional<Expression>& g = spacing ? g1_ : g2_;
  if (!g) return std::nullopt;
  const Expression* gp = &*g;
  const AttackType type = type_;
  if (const PiecewiseLinear* t = gp->table()) {
    std::vector<double> y = t->y();
    for (double& v : y) v = EffectiveValue(type, v, w);
    return Expression::Table(PiecewiseLinear(t->x(), std::move(y), t->outside(), gp->text()),
                             gp->text(), var);
  }
  // The exact derivative when g has one (d/dx of w g and of 1 + w (g - 1): w g').
  const Expression* d = gp->Partial(var);
  if (gp->OwnVariableOnly() && w == 1.0) {
    if (d == nullptr) return Expression::FromFunction([gp](double x) { return (*gp)(x); }, gp->text(), var);
    return Expression::FromFunction([gp](double x) { return (*gp)(x); }, gp->text(), var,
                                    [d](double x) { return (*d)(x); });
  }
  // The point with the measurement set to x, without naming it (no string compares per call).
  const auto point = [base, spacing](double x) {
    AttackPoint q = base;
    (spacing ? q.s : q.dv) = x;
    return q;
  };
  const auto value = [gp, point, w, type](double x) { return EffectiveValue(type, gp->At(point(x)), w); };
  if (d == nullptr) return Expression::FromFunction(value, gp->text(), var);
  return Expression::FromFunction(value, gp->text(), var,
                                  [d, point, w](double x) { return w * d->At(point(x)); });
}

namespace {
// The parameters of a content falsification or a ghost ("" for the other kinds).
std::string DescribeMessageContent(const MessageAttack& m) {
  using K = MessageAttack::Kind;
  const auto pair = [](double x, double y) { return FormatNumber(x) + "," + FormatNumber(y) + " m"; };
  switch (m.kind) {
    case K::kConstSpeed: case K::kConstSpeedOffset: return " " + FormatNumber(m.value) + " m/s";
    case K::kRandomSpeed: case K::kRandomSpeedOffset: return " " + FormatNumber(m.range) + " m/s";
    case K::kConstPos: case K::kConstPosOffset: return " " + pair(m.value, m.value_y);
    case K::kRandomPos: case K::kRandomPosOffset: return " " + pair(m.range, m.range_y);
    case K::kGhost:
      return " gap " + FormatNumber(m.ghost_gap_m) + " m, decel " + FormatNumber(m.ghost_decel) +
             " m/s^2" + (m.ghost_replace ? ", replacing" : "");
    default: return "";
  }
}
}  // namespace

std::string SensorAttack::Describe() const {
  // A V2V attack names only the functions it has ("leaderSpeed = vl+2", not "g1 = none, ...").
  const bool v2v_only = (FalsifiesV2v() || message_) && !g1_ && !g2_ && !consistent_;
  std::string out;
  if (!v2v_only) {
    out = "g1 = " + (g1_ ? g1_->text() : std::string("none"));
    out += ", g2 = " + (consistent_ ? std::string("consistent") : g2_ ? g2_->text() : std::string("none"));
  }
  if (g3_) out += (out.empty() ? "" : ", ") + std::string("leaderSpeed = ") + g3_->text();
  if (g4_) out += (out.empty() ? "" : ", ") + std::string("leaderAccel = ") + g4_->text();
  if (beacon_speed_consistent_) out += ", leaderSpeed = consistent";
  if (beacon_accel_consistent_) out += ", leaderAccel = consistent";
  if (message_) {
    out += (out.empty() ? "" : ", ") + std::string("message = ") + ToString(message_->kind);
    if (message_->kind == MessageAttack::Kind::kDelay || message_->kind == MessageAttack::Kind::kReplay) {
      out += " " + FormatNumber(message_->delay_s) + " s";
      if (message_->delay_rate > 0.0) out += " + " + FormatNumber(message_->delay_rate) + " tau";
    }
    if (message_->kind == MessageAttack::Kind::kJam && message_->loss < 1.0) {
      out += " " + FormatNumber(message_->loss);
    }
    out += DescribeMessageContent(*message_);
    if (message_->from == MessageAttack::From::kPredecessor) out += " from predecessor";
    if (message_->from == MessageAttack::From::kPlatoonLeader) out += " from platoonLeader";
  }
  if (!profile_.Identity()) out += ", " + profile_.Describe();
  return out;
}

}  // namespace accattack
