#include "io/attack_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <span>

#include "io/xml_file.h"
#include "util/error.h"
#include "util/formula.h"
#include "util/seeded_hash.h"

namespace accattack {

const SensorAttack* AttackSet::ForVehicle(const std::string& vehicle) const {
  for (const auto& a : attacks) {
    for (const auto& v : a->vehicles()) {
      if (v == vehicle) return a.get();
    }
  }
  return nullptr;
}

const SensorAttack* AttackAssigner::Assign(const std::string& id, const std::string& vtype) {
  for (size_t i = 0; i < set_->attacks.size(); ++i) {
    const SensorAttack& a = *set_->attacks[i];
    const AttackTargets& tg = a.targets();
    bool hit = false;
    if (std::holds_alternative<ListedTargets>(tg)) {
      hit = std::find(a.vehicles().begin(), a.vehicles().end(), id) != a.vehicles().end();
    } else if (const auto* v = std::get_if<VTypeTargets>(&tg)) {
      hit = v->vtype == vtype;
    } else if (const auto* sh = std::get_if<ShareTargets>(&tg)) {
      hit = UniformFromId(static_cast<std::uint64_t>(sh->seed) ^ 0x5bd1e995ull, id) < sh->share;
    } else if (const auto* c = std::get_if<CountTargets>(&tg)) {
      hit = taken_[i] < c->count;
    }
    if (hit) {
      ++taken_[i];
      return &a;
    }
  }
  return nullptr;
}

namespace {

// AttackActivation draws every switch: means below SUMO's 1 ms time resolution switch unseen
// many times per step, and meanOn="1e-300" would never finish
// (tests/fuzz/regressions/attacks/random_tiny_mean.xml).
constexpr ValueRange kMeanRange{1e-3, kMaxTime_s, false, false, "s"};
constexpr long kMaxCount = 10000000;  // count= [vehicles]
constexpr ValueRange kDelayRange{0.0, kMaxTime_s, false, false, "s"};  // messageDelay= (>= 0)

// The variables an attack function may read besides its own: the other measurement, own
// speed and the time since onset.
std::vector<std::string> ExtraVariables(const char* var) {
  const std::string v(var);
  if (v == "vl" || v == "al") return {};  // leaderSpeed, leaderAccel: of their own field only
  return v == "s" ? std::vector<std::string>{"dv", "v", "tau"}
                  : std::vector<std::string>{"s", "v", "tau"};
}

// Attribute values given as code (the Python API's callables), by attribute name; each is
// taken once.
using CodeValues = std::map<std::string, Expression>;

std::optional<Expression> CompileAttr(const ElementReader& r, const char* attr, const char* var,
                                      const std::map<std::string, double>& constants,
                                      CodeValues& code) {
  auto text = r.OptionalString(attr);
  if (!text) return std::nullopt;
  if (auto it = code.find(attr); it != code.end()) {
    Expression g = std::move(it->second);
    code.erase(it);
    return g;
  }
  try {
    return Expression::Compile(*text, var, constants, ExtraVariables(var));
  } catch (const InvalidInput& e) {
    r.Fail("attribute " + std::string(attr) + ": " + e.what());
  }
}

// A number written as a muParser expression of the constants (study parameters): "5", "T",
// "10*a1+10*a2".
double ConstantValue(const ElementReader& r, const std::string& attr, const std::string& text,
                     const std::map<std::string, double>& constants) {
  double x = 0.0;
  try {
    const Formula f = Formula::Compile(text, {}, constants);
    x = f(std::span<const double>());
  } catch (const InvalidInput& e) {
    r.Fail(attr + ": " + e.what());
  }
  // Outside the try: r.Fail's own InvalidInput would otherwise be located a second time.
  if (!std::isfinite(x)) r.Fail(attr + ": '" + text + "' is " + FormatNumber(x) + ", expected a finite number");
  return x;
}

// "x0:y0 x1:y1 ...": knots separated by blanks, each position and value a number or an
// expression of the constants without blanks.
PiecewiseLinear ReadKnots(const ElementReader& r, const char* attr,
                          const std::map<std::string, double>& constants,
                          PiecewiseLinear::Outside outside) {
  std::vector<double> x, y;
  const std::vector<std::string> words = SplitIds(r.String(attr));
  if (words.empty()) r.Fail(std::string(attr) + ": no knots (expected \"x0:y0 x1:y1 ...\")");
  for (const std::string& w : words) {
    const size_t colon = w.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == w.size() ||
        w.find(':', colon + 1) != std::string::npos) {
      r.Fail(std::string(attr) + ": '" + w + "' is not a knot x:y (blanks separate knots, so an "
             "expression in a knot has none)");
    }
    x.push_back(ConstantValue(r, attr, w.substr(0, colon), constants));
    y.push_back(ConstantValue(r, attr, w.substr(colon + 1), constants));
  }
  try {
    return PiecewiseLinear(std::move(x), std::move(y), outside, attr);
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
}

// spacing="g1" or spacingTable="s:g ..." (the same for the relative speed), at most one.
std::optional<Expression> ReadFunction(const ElementReader& r, const char* attr,
                                       const char* table_attr, const char* var,
                                       const std::map<std::string, double>& constants,
                                       CodeValues& code) {
  if (r.Has(attr) && r.Has(table_attr)) {
    r.Fail(std::string("gives both ") + attr + " and " + table_attr + ": use one");
  }
  if (!r.Has(table_attr)) return CompileAttr(r, attr, var, constants, code);
  PiecewiseLinear t = ReadKnots(r, table_attr, constants, PiecewiseLinear::Outside::kExtend);
  const std::string text = "table(" + t.Text() + ")";
  return Expression::Table(std::move(t), text, var);
}

// rampIn, rampOut, rampShape, weight: the time profile.
TimeProfile ReadProfile(const ElementReader& r, const std::map<std::string, double>& constants) {
  TimeProfile p;
  if (r.Has("rampIn")) p.ramp_in_s = ConstantValue(r, "rampIn", r.String("rampIn"), constants);
  if (r.Has("rampOut")) p.ramp_out_s = ConstantValue(r, "rampOut", r.String("rampOut"), constants);
  if (r.Has("rampShape")) {
    const std::string shape = r.String("rampShape");
    if (shape == "linear") {
      p.shape = TimeProfile::Shape::kLinear;
    } else if (shape == "smooth") {
      p.shape = TimeProfile::Shape::kSmooth;
    } else {
      r.Fail("rampShape=\"" + shape + "\": expected linear or smooth");
    }
    if (!r.Has("rampIn") && !r.Has("rampOut")) r.Fail("rampShape needs rampIn or rampOut");
  }
  if (r.Has("weight")) {
    p.weight.push_back(ReadKnots(r, "weight", constants, PiecewiseLinear::Outside::kHold));
  }
  try {
    p.Validate();
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
  return p;
}

// <attacks spacingMin spacingMax relativeSpeedMin relativeSpeedMax>: the check's domain.
AttackDomain ReadDomain(const ElementReader& r) {
  AttackDomain d;
  d.where = r.Where();
  d.s_min = r.OptionalDouble("spacingMin", kSpacingDomainRange);
  d.s_max = r.OptionalDouble("spacingMax", kSpacingDomainRange);
  d.dv_min = r.OptionalDouble("relativeSpeedMin", kRelativeSpeedDomainRange);
  d.dv_max = r.OptionalDouble("relativeSpeedMax", kRelativeSpeedDomainRange);
  const auto require_order = [&](const char* lo_name, const std::optional<double>& lo,
                                 const char* hi_name, const std::optional<double>& hi) {
    if (lo && hi && !(*lo < *hi)) {
      r.Fail(std::string("empty domain: ") + lo_name + "=" + FormatNumber(*lo) +
             " must be less than " + hi_name + "=" + FormatNumber(*hi));
    }
  };
  require_order("spacingMin", d.s_min, "spacingMax", d.s_max);
  require_order("relativeSpeedMin", d.dv_min, "relativeSpeedMax", d.dv_max);
  return d;
}

// type: required unless the attack is a message attack alone (then it combines nothing).
AttackType ReadType(const ElementReader& r, bool message_only) {
  if (message_only && !r.Has("type")) return AttackType::kAdditive;
  const std::string type_text = r.String("type");
  if (type_text == "additive") return AttackType::kAdditive;
  if (type_text == "multiplicative") return AttackType::kMultiplicative;
  r.Fail("attribute type=\"" + type_text + "\": expected additive or multiplicative");
}

// An attack that is NaN/inf at every plausible measurement would silently do nothing (the
// controller falls back to the truth): refuse it up front.
void RequireSomewhereFinite(const ElementReader& r, const std::optional<Expression>& g,
                            const char* attr, double lo, double hi) {
  if (!g || g->IsCode()) return;  // code runs only when the run calls it (FromCallable checks it there)
  for (int i = 0; i <= 1000; ++i) {
    // The other variables at 0 (tau: the onset), own speed at 20 m/s.
    const AttackPoint p = WithValue({0.0, 0.0, 20.0, 0.0}, g->variable(), lo + (hi - lo) * i / 1000.0);
    if (std::isfinite(g->At(p))) return;
  }
  r.Fail("attribute " + std::string(attr) + "=\"" + g->text() + "\" is NaN or infinite at every " +
         g->variable() + " in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
}

// A table is finite at its knots (PiecewiseLinear), but a slope can overflow ("0:0 1e-300:-1e300"
// rises by 1e300 over 1e-300 m: infinite between and beyond the knots but one), and a finite
// slope continued beyond the end knots can overflow before an end of the plausible range.
// Either leaves a table NaN or infinite at nearly every measurement: refuse it up front.
void RequireFiniteTable(const ElementReader& r, const std::optional<Expression>& g,
                        const char* attr, double lo, double hi) {
  const PiecewiseLinear* t = g ? g->table() : nullptr;
  if (t == nullptr) return;
  const auto knot = [&](size_t i) {
    return "knot " + std::to_string(i + 1) + " (" + FormatNumber(t->x()[i]) + ":" +
           FormatNumber(t->y()[i]) + ")";
  };
  for (size_t i = 0; i + 1 < t->knots(); ++i) {
    const double slope = t->SegmentSlope(i);
    if (std::isfinite(slope)) continue;
    r.Fail(std::string(attr) + ": the slope from " + knot(i) + " to " + knot(i + 1) + " is " +
           FormatNumber(slope) + ", expected a finite number (the table would be NaN or "
           "infinite between them and beyond)");
  }
  for (const double x : {lo, hi}) {
    const double y = (*t)(x);
    if (std::isfinite(y)) continue;
    r.Fail(std::string(attr) + ": the table is " + FormatNumber(y) + " at " + g->variable() +
           " = " + FormatNumber(x) + " (continued linearly beyond its end knots), expected finite "
           "over " + g->variable() + " in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
}

// The message attack attributes (ReadAttack's list and ReadMessage's "needs message=").
constexpr const char* kMessageAttributes[] = {"messageDelay", "messageDelayRate", "messageLoss",
                                             "messageFrom", "messageValue", "messageRange",
                                             "ghostGap", "ghostDecel", "ghostMode"};

// message= names, in ToString's spelling.
constexpr MessageAttack::Kind kMessageKinds[] = {
    MessageAttack::Kind::kDelay,           MessageAttack::Kind::kJam,
    MessageAttack::Kind::kFreeze,          MessageAttack::Kind::kReplay,
    MessageAttack::Kind::kEventualStop,    MessageAttack::Kind::kConstSpeed,
    MessageAttack::Kind::kConstSpeedOffset, MessageAttack::Kind::kRandomSpeed,
    MessageAttack::Kind::kRandomSpeedOffset, MessageAttack::Kind::kConstPos,
    MessageAttack::Kind::kConstPosOffset,  MessageAttack::Kind::kRandomPos,
    MessageAttack::Kind::kRandomPosOffset, MessageAttack::Kind::kGhost};

bool SpeedKind(MessageAttack::Kind k) {
  using K = MessageAttack::Kind;
  return k == K::kConstSpeed || k == K::kConstSpeedOffset || k == K::kRandomSpeed ||
         k == K::kRandomSpeedOffset;
}
bool PosKind(MessageAttack::Kind k) {
  using K = MessageAttack::Kind;
  return k == K::kConstPos || k == K::kConstPosOffset || k == K::kRandomPos || k == K::kRandomPosOffset;
}
bool ValueKind(MessageAttack::Kind k) {
  using K = MessageAttack::Kind;
  return k == K::kConstSpeed || k == K::kConstSpeedOffset || k == K::kConstPos || k == K::kConstPosOffset;
}

MessageAttack::Kind ReadMessageKind(const ElementReader& r) {
  const std::string kind = r.String("message");
  for (const MessageAttack::Kind k : kMessageKinds) {
    if (kind == ToString(k)) return k;
  }
  std::string names;
  for (const MessageAttack::Kind k : kMessageKinds) {
    names += std::string(names.empty() ? "" : k == MessageAttack::Kind::kGhost ? " or " : ", ") + ToString(k);
  }
  r.Fail("message=\"" + kind + "\": expected " + names);
}

// "x,y" [m]: two finite numbers.
std::pair<double, double> ReadPair(const ElementReader& r, const char* attr) {
  const std::string text = r.String(attr);
  const size_t comma = text.find(',');
  const auto number = [](const std::string& t) -> std::optional<double> {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x)) return std::nullopt;
    return x;
  };
  const auto x = comma == std::string::npos ? std::nullopt : number(text.substr(0, comma));
  const auto y = comma == std::string::npos ? std::nullopt : number(text.substr(comma + 1));
  if (!x || !y) r.Fail(std::string(attr) + "=\"" + text + "\": expected a position \"x,y\" [m] (two finite numbers)");
  return {*x, *y};
}

// messageValue / messageRange of the speed and position falsifications.
void ReadFalsification(const ElementReader& r, MessageAttack& m) {
  using K = MessageAttack::Kind;
  const char* attr = ValueKind(m.kind) ? "messageValue" : "messageRange";
  if (!r.Has(attr)) {
    r.Fail("message=\"" + std::string(ToString(m.kind)) + "\" needs " + attr +
           (SpeedKind(m.kind) ? " [m/s]" : " \"x,y\" [m]"));
  }
  if (SpeedKind(m.kind)) {
    const double x = r.Double(attr);
    if (m.kind == K::kConstSpeed && !(x >= 0.0 && x <= 100.0)) {
      r.Fail("messageValue=" + FormatNumber(x) + ": expected a speed in [0, 100] [m/s]");
    }
    if (m.kind == K::kConstSpeedOffset && !(x != 0.0 && std::abs(x) <= 100.0)) {
      r.Fail("messageValue=" + FormatNumber(x) + ": expected an offset in [-100, 100] [m/s], not 0");
    }
    if (!ValueKind(m.kind) && !(x > 0.0 && x <= 100.0)) {
      r.Fail("messageRange=" + FormatNumber(x) + ": expected a range in (0, 100] [m/s]");
    }
    (ValueKind(m.kind) ? m.value : m.range) = x;
    return;
  }
  const auto [x, y] = ReadPair(r, attr);
  if (ValueKind(m.kind)) {
    if (m.kind == K::kConstPosOffset && x == 0.0 && y == 0.0) r.Fail("messageValue=\"0,0\" offsets nothing");
    m.value = x;
    m.value_y = y;
    return;
  }
  if (!(x >= 0.0 && y >= 0.0) || (x == 0.0 && y == 0.0)) {
    r.Fail(std::string("messageRange=\"") + r.String(attr) + "\": expected ranges >= 0 [m], not both 0");
  }
  m.range = x;
  m.range_y = y;
}

void ReadGhost(const ElementReader& r, MessageAttack& m) {
  m.ghost_gap_m = r.Double("ghostGap", 0.0, ValueRange{-1000.0, 1000.0, false, false, "m"});
  m.ghost_decel = r.Double("ghostDecel", 0.0, ValueRange{0.0, 20.0, false, false, "m/s^2"});
  const std::string mode = r.OptionalString("ghostMode").value_or("add");
  if (mode != "add" && mode != "replace") r.Fail("ghostMode=\"" + mode + "\": expected add or replace");
  m.ghost_replace = mode == "replace";
}

// Each attribute belongs to some kinds: any other kind's is refused.
void RefuseOtherKindsAttributes(const ElementReader& r, const MessageAttack& m) {
  const auto only_for = [&](const char* attr, bool fits, const char* kinds) {
    if (r.Has(attr) && !fits) r.Fail(std::string(attr) + " is for message=" + kinds + " only");
  };
  using K = MessageAttack::Kind;
  only_for("messageDelay", m.kind == K::kDelay || m.kind == K::kReplay, "\"delay\" or \"replay\"");
  only_for("messageDelayRate", m.kind == K::kDelay, "\"delay\"");
  only_for("messageLoss", m.kind == K::kJam, "\"jam\"");
  only_for("messageValue", ValueKind(m.kind),
           "\"constSpeed\", \"constSpeedOffset\", \"constPos\" or \"constPosOffset\"");
  only_for("messageRange", (SpeedKind(m.kind) || PosKind(m.kind)) && !ValueKind(m.kind),
           "\"randomSpeed\", \"randomSpeedOffset\", \"randomPos\" or \"randomPosOffset\"");
  for (const char* a : {"ghostGap", "ghostDecel", "ghostMode"}) only_for(a, m.kind == K::kGhost, "\"ghost\"");
}

// message= (attack/message_attack.h) and its attributes; messageFrom: the receiver's links it
// takes. None without message=.
std::optional<MessageAttack> ReadMessage(const ElementReader& r) {
  if (!r.Has("message")) {
    for (const char* a : kMessageAttributes) {
      if (r.Has(a)) r.Fail(std::string(a) + " needs message=");
    }
    return std::nullopt;
  }
  MessageAttack m;
  m.kind = ReadMessageKind(r);
  using K = MessageAttack::Kind;
  if (m.kind == K::kDelay) {
    if (!r.Has("messageDelay")) r.Fail("message=\"delay\" needs messageDelay [s]");
    m.delay_s = r.Double("messageDelay", kDelayRange);
    m.delay_rate = r.Double("messageDelayRate", 0.0);
    if (!(m.delay_rate >= 0.0 && m.delay_rate < 1.0)) {
      r.Fail("messageDelayRate=" + FormatNumber(m.delay_rate) +
             ": expected a rate in [0, 1) [s/s] (the delay may not grow as fast as time)");
    }
    if (!(m.delay_s > 0.0 || m.delay_rate > 0.0)) {
      r.Fail("message=\"delay\" with messageDelay=0 and no messageDelayRate delays nothing");
    }
  } else if (m.kind == K::kJam) {
    m.loss = r.Double("messageLoss", 1.0);
    if (!(m.loss > 0.0 && m.loss <= 1.0)) {
      r.Fail("messageLoss=" + FormatNumber(m.loss) + ": expected a probability in (0, 1]");
    }
  } else if (m.kind == K::kReplay) {
    if (!r.Has("messageDelay")) r.Fail("message=\"replay\" needs messageDelay [s] (the recording's age)");
    m.delay_s = r.Double("messageDelay", kDurationRange);
  } else if (SpeedKind(m.kind) || PosKind(m.kind)) {
    ReadFalsification(r, m);
  } else if (m.kind == K::kGhost) {
    ReadGhost(r, m);
  }
  RefuseOtherKindsAttributes(r, m);
  if (r.Has("messageFrom")) {
    const std::string from = r.String("messageFrom");
    if (from == "predecessor") {
      m.from = MessageAttack::From::kPredecessor;
    } else if (from == "platoonLeader") {
      m.from = MessageAttack::From::kPlatoonLeader;
    } else {
      r.Fail("messageFrom=\"" + from + "\": expected predecessor or platoonLeader");
    }
  }
  return m;
}

// The schedule kinds an <attack> uses (at most one besides the window).
struct ScheduleKinds {
  bool periodic = false;
  bool random = false;
  bool triggered = false;
};

// Schedule: a window [begin, end) (end omitted: until the run ends) plus at most one of
// periodic, random intermittent or triggered.
AttackSchedule ReadSchedule(const ElementReader& r, ScheduleKinds& kinds) {
  kinds.periodic = r.Has("period") || r.Has("duty");
  kinds.random = r.Has("meanOn") || r.Has("meanOff");
  kinds.triggered = r.Has("triggerEdge") || r.Has("triggerSpacingBelow") ||
                    r.Has("triggerSpeedBelow") || r.Has("duration");
  if (kinds.periodic + kinds.random + kinds.triggered > 1) {
    r.Fail("mixes schedule kinds: use period/duty, or meanOn/meanOff, or trigger*/duration");
  }
  if (kinds.periodic) {
    PeriodicSchedule p{r.Double("period", 0.0, kDurationRange), r.Double("duty", 1.0)};
    if (!(p.period > 0.0 && p.duty > 0.0 && p.duty <= 1.0)) {
      r.Fail("period=" + FormatNumber(p.period) + " duty=" + FormatNumber(p.duty) +
             ": expected period > 0 and duty in (0, 1]");
    }
    return p;
  }
  if (kinds.random) {
    RandomSchedule rs{r.Double("meanOn", 0.0), r.Double("meanOff", 0.0), r.Integer("seed", 0)};
    if (!(kMeanRange.Contains(rs.mean_on) && kMeanRange.Contains(rs.mean_off))) {
      r.Fail("meanOn=" + FormatNumber(rs.mean_on) + " meanOff=" + FormatNumber(rs.mean_off) +
             ": expected both >= 0.001 [s] (SUMO's time resolution) and <= " +
             FormatNumber(kMaxTime_s) + " [s]");
    }
    return rs;
  }
  if (kinds.triggered) {
    TriggeredSchedule tr;
    tr.edge = r.OptionalString("triggerEdge");
    if (r.Has("triggerSpacingBelow")) {
      tr.spacing_below_m = r.Double("triggerSpacingBelow", kSpacingDomainRange);
    }
    if (r.Has("triggerSpeedBelow")) tr.speed_below_mps = r.Double("triggerSpeedBelow", kSpeedRange);
    tr.duration_s = r.Double("duration", 0.0, kDurationRange);
    if (!(tr.duration_s > 0.0)) r.Fail("a triggered attack needs duration > 0 [s]");
    if (!tr.edge && !tr.spacing_below_m && !tr.speed_below_mps) {
      r.Fail("a triggered attack needs triggerEdge, triggerSpacingBelow or triggerSpeedBelow");
    }
    return tr;
  }
  return FixedSchedule{};
}

TimeWindow ReadWindow(const ElementReader& r, const ScheduleKinds& kinds) {
  const bool needs_window = !kinds.triggered && !kinds.random;
  TimeWindow w{needs_window ? r.Double("begin", kTimeRange) : r.Double("begin", 0.0, kTimeRange),
               r.Has("end") ? r.Double("end", kTimeRange)
                            : std::numeric_limits<double>::infinity()};
  if (needs_window && !r.Has("end")) r.Fail("is missing the required attribute 'end'");
  if (!(w.end > w.begin)) {
    r.Fail("end=" + FormatNumber(w.end) + " must be greater than begin=" + FormatNumber(w.begin));
  }
  return w;
}

// Targets: exactly one selector (vehicles by id, vType, share or count).
AttackTargets ReadTargets(const ElementReader& r, const ScheduleKinds& kinds,
                          std::vector<std::string>& vehicles) {
  const int selectors = r.Has("vehicles") + r.Has("vType") + r.Has("share") + r.Has("count");
  if (selectors != 1) {
    r.Fail("needs exactly one target: vehicles=\"ids\", vType, share or count (has " +
           std::to_string(selectors) + ")");
  }
  if (r.Has("seed") && !r.Has("share") && !kinds.random) {
    r.Fail("seed is only meaningful with share or meanOn/meanOff");
  }
  if (r.Has("vehicles")) {
    vehicles = r.IdList("vehicles");
    return ListedTargets{};
  }
  if (r.Has("vType")) return VTypeTargets{r.String("vType")};
  if (r.Has("share")) {
    ShareTargets sh{r.Double("share", 0.0), r.Integer("seed", 0)};
    if (!(sh.share >= 0.0 && sh.share <= 1.0)) {
      r.Fail("share=" + FormatNumber(sh.share) + ", expected a fraction in [0, 1]");
    }
    return sh;
  }
  return CountTargets{r.Integer("count", 0, 0, kMaxCount)};
}

// A vehicle is attacked by one attack at most, and listed once.
void ClaimVehicles(const ElementReader& r, const AttackSet& set,
                   const std::vector<std::string>& vehicles,
                   std::map<std::string, size_t>& vehicle_owner) {
  for (const auto& v : vehicles) {
    auto [it, fresh] = vehicle_owner.emplace(v, set.attacks.size());
    // Listed twice in this attack: it is not in set.attacks yet (tools/run-fuzz.sh finding).
    if (!fresh && it->second == set.attacks.size()) {
      r.Fail("vehicles lists vehicle '" + v + "' twice");
    }
    if (!fresh) {
      r.Fail("vehicle '" + v + "' is already attacked by '" + set.attacks[it->second]->id() +
             "' (" + set.where[it->second] + "); at most one attack per vehicle");
    }
  }
}

void ReadAttack(const XmlFile& xml, pugi::xml_node node,
                const std::map<std::string, double>& constants, std::set<std::string>& ids,
                std::map<std::string, size_t>& vehicle_owner, AttackSet& set, CodeValues& code) {
  ElementReader r(xml, node,
                  {"id", "type", "spacing", "relativeSpeed", "spacingTable", "relativeSpeedTable",
                   "leaderSpeed", "leaderAccel", "rampIn", "rampOut", "rampShape", "weight", "vehicles", "vType", "share",
                   "count", "seed", "begin", "end", "period", "duty", "meanOn", "meanOff",
                   "triggerEdge", "triggerSpacingBelow", "triggerSpeedBelow", "duration", "message",
                   "messageDelay", "messageDelayRate", "messageLoss", "messageFrom", "messageValue",
                   "messageRange", "ghostGap", "ghostDecel", "ghostMode"});
  RejectUnknownChildren(xml, node, {});
  const std::string id = r.String("id");
  if (!ids.insert(id).second) r.Fail("duplicate attack id '" + id + "'");
  std::optional<MessageAttack> message = ReadMessage(r);
  const bool message_only = message && !r.Has("spacing") && !r.Has("spacingTable") &&
                            !r.Has("relativeSpeed") && !r.Has("relativeSpeedTable") &&
                            !r.Has("leaderSpeed") && !r.Has("leaderAccel");
  const AttackType type = ReadType(r, message_only);
  const bool consistent = r.OptionalString("relativeSpeed") == std::optional<std::string>("consistent");
  if (consistent && r.Has("relativeSpeedTable")) {
    r.Fail("relativeSpeed=\"consistent\" and relativeSpeedTable both give the relative speed: use one");
  }
  auto g1 = ReadFunction(r, "spacing", "spacingTable", "s", constants, code);
  auto g2 = consistent ? std::nullopt
                       : ReadFunction(r, "relativeSpeed", "relativeSpeedTable", "dv", constants, code);
  RequireFiniteTable(r, g1, "spacingTable", 0.0, 500.0);
  RequireFiniteTable(r, g2, "relativeSpeedTable", -50.0, 50.0);
  RequireSomewhereFinite(r, g1, "spacing", 0.0, 500.0);
  RequireSomewhereFinite(r, g2, "relativeSpeed", -50.0, 50.0);
  // leaderSpeed="consistent", leaderAccel="consistent": the beacon follows the radar (issue 33).
  const bool speed_story = r.OptionalString("leaderSpeed") == std::optional<std::string>("consistent");
  const bool accel_story = r.OptionalString("leaderAccel") == std::optional<std::string>("consistent");
  auto g3 = speed_story ? std::nullopt : CompileAttr(r, "leaderSpeed", "vl", constants, code);
  auto g4 = accel_story ? std::nullopt : CompileAttr(r, "leaderAccel", "al", constants, code);
  RequireSomewhereFinite(r, g3, "leaderSpeed", 0.0, 50.0);
  RequireSomewhereFinite(r, g4, "leaderAccel", -10.0, 10.0);
  if (!g1 && !g2 && !g3 && !g4 && !message && !speed_story && !accel_story) {
    r.Fail("falsifies nothing: give spacing=\"g1(s)\", relativeSpeed=\"g2(dv)\", "
           "leaderSpeed=\"g3(vl)\", leaderAccel=\"g4(al)\" and/or message=\"...\" (a message attack)");
  }
  const TimeProfile profile = ReadProfile(r, constants);
  if (message_only && !profile.Identity()) {
    r.Fail("a message attack is on or off: rampIn, rampOut and weight weight value functions "
           "(spacing, relativeSpeed, leaderSpeed, leaderAccel) only");
  }
  ScheduleKinds kinds;
  AttackSchedule sched = ReadSchedule(r, kinds);
  const TimeWindow w = ReadWindow(r, kinds);
  std::vector<std::string> vehicles;
  const AttackTargets tg = ReadTargets(r, kinds, vehicles);
  ClaimVehicles(r, set, vehicles, vehicle_owner);
  set.attacks.push_back(std::make_unique<SensorAttack>(id, type, std::move(g1), std::move(g2),
                                                       w, std::move(vehicles)));
  set.attacks.back()->SetTargets(tg);
  set.attacks.back()->SetSchedule(sched);
  set.attacks.back()->SetV2v(std::move(g3), std::move(g4));
  set.attacks.back()->SetMessage(message);
  try {
    set.attacks.back()->SetProfile(profile);
    set.attacks.back()->SetConsistent(consistent);
    set.attacks.back()->SetConsistentBeacon(speed_story, accel_story);
  } catch (const InvalidInput& e) {
    r.Fail(e.what());
  }
  set.where.push_back(r.Where());
}

// The one builder of an attack set: every <attack> of `xml` (a file, or the Python API's text).
AttackSet ReadAttacks(const XmlFile& xml, const std::map<std::string, double>& constants,
                      std::vector<CodeValues> code) {
  const pugi::xml_node root = xml.Root("attacks");
  const ElementReader root_reader(
      xml, root, {"spacingMin", "spacingMax", "relativeSpeedMin", "relativeSpeedMax"});
  RejectUnknownChildren(xml, root, {"attack"});
  AttackSet set;
  set.file = xml.path();
  set.domain = ReadDomain(root_reader);
  std::set<std::string> ids;
  std::map<std::string, size_t> vehicle_owner;
  size_t i = 0;
  CodeValues none;
  for (const pugi::xml_node& node : root.children("attack")) {
    ReadAttack(xml, node, constants, ids, vehicle_owner, set, i < code.size() ? code[i] : none);
    ++i;
  }
  return set;
}

}  // namespace

AttackSet LoadAttacks(const std::filesystem::path& file,
                      const std::map<std::string, double>& constants) {
  return ReadAttacks(XmlFile::LoadOwn(file), constants, {});
}

AttackSet LoadAttacksFromText(const std::string& name, std::string text,
                              std::vector<std::map<std::string, Expression>> code) {
  return ReadAttacks(XmlFile::FromText(name, std::move(text)), {}, std::move(code));
}

}  // namespace accattack
