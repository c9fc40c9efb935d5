#include "io/attack_loader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "io/xml_file.h"
#include "util/error.h"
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
    if (!a.vehicles().empty()) {
      hit = std::find(a.vehicles().begin(), a.vehicles().end(), id) != a.vehicles().end();
    } else if (!tg.vtype.empty()) {
      hit = tg.vtype == vtype;
    } else if (tg.share >= 0.0) {
      hit = UniformFromId(static_cast<std::uint64_t>(tg.seed) ^ 0x5bd1e995ull, id) < tg.share;
    } else if (tg.count >= 0) {
      hit = taken_[i] < tg.count;
    }
    if (hit) {
      ++taken_[i];
      return &a;
    }
  }
  return nullptr;
}

namespace {
std::optional<Expression> CompileAttr(const ElementReader& r, const char* attr, const char* var,
                                      const std::map<std::string, double>& constants) {
  auto text = r.OptionalString(attr);
  if (!text) return std::nullopt;
  try {
    return Expression::Compile(*text, var, constants);
  } catch (const InvalidInput& e) {
    r.Fail("attribute " + std::string(attr) + ": " + e.what());
  }
}
}  // namespace

AttackSet LoadAttacks(const std::filesystem::path& file,
                      const std::map<std::string, double>& constants) {
  const XmlFile xml = XmlFile::Load(file);
  const pugi::xml_node root = xml.Root("attacks");
  const ElementReader root_reader(
      xml, root, {"spacingMin", "spacingMax", "relativeSpeedMin", "relativeSpeedMax"});
  RejectUnknownChildren(xml, root, {"attack"});
  AttackSet set;
  set.file = file;
  set.domain.where = root_reader.Where();
  set.domain.s_min = root_reader.OptionalDouble("spacingMin");
  set.domain.s_max = root_reader.OptionalDouble("spacingMax");
  set.domain.dv_min = root_reader.OptionalDouble("relativeSpeedMin");
  set.domain.dv_max = root_reader.OptionalDouble("relativeSpeedMax");
  const auto require_order = [&](const char* lo_name, const std::optional<double>& lo,
                                 const char* hi_name, const std::optional<double>& hi) {
    if (lo && hi && !(*lo < *hi)) {
      root_reader.Fail(std::string("empty domain: ") + lo_name + "=" + FormatNumber(*lo) +
                       " must be less than " + hi_name + "=" + FormatNumber(*hi));
    }
  };
  require_order("spacingMin", set.domain.s_min, "spacingMax", set.domain.s_max);
  require_order("relativeSpeedMin", set.domain.dv_min, "relativeSpeedMax", set.domain.dv_max);
  std::set<std::string> ids;
  std::map<std::string, size_t> vehicle_owner;
  for (const pugi::xml_node& node : root.children("attack")) {
    ElementReader r(xml, node,
                    {"id", "type", "spacing", "relativeSpeed", "vehicles", "vType", "share",
                     "count", "seed", "begin", "end", "period", "duty", "meanOn", "meanOff",
                     "triggerEdge", "triggerSpacingBelow", "triggerSpeedBelow", "duration"});
    RejectUnknownChildren(xml, node, {});
    const std::string id = r.String("id");
    if (!ids.insert(id).second) r.Fail("duplicate attack id '" + id + "'");
    const std::string type_text = r.String("type");
    AttackType type;
    if (type_text == "additive") {
      type = AttackType::kAdditive;
    } else if (type_text == "multiplicative") {
      type = AttackType::kMultiplicative;
    } else {
      r.Fail("attribute type=\"" + type_text + "\": expected additive or multiplicative");
    }
    auto g1 = CompileAttr(r, "spacing", "s", constants);
    auto g2 = CompileAttr(r, "relativeSpeed", "dv", constants);
    // An attack that is NaN/inf at every plausible measurement would silently do nothing (the
    // controller falls back to the truth): refuse it up front.
    const auto require_somewhere_finite = [&](const std::optional<Expression>& g, const char* attr,
                                              double lo, double hi) {
      if (!g) return;
      for (int i = 0; i <= 1000; ++i) {
        if (std::isfinite((*g)(lo + (hi - lo) * i / 1000.0))) return;
      }
      r.Fail("attribute " + std::string(attr) + "=\"" + g->text() + "\" is NaN or infinite at every " +
             g->variable() + " in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
    };
    require_somewhere_finite(g1, "spacing", 0.0, 500.0);
    require_somewhere_finite(g2, "relativeSpeed", -50.0, 50.0);
    if (!g1 && !g2) r.Fail("falsifies nothing: give spacing=\"g1(s)\" and/or relativeSpeed=\"g2(dv)\"");

    // Schedule: a window [begin, end) (end omitted: until the run ends) plus at most one of
    // periodic, random intermittent or triggered.
    AttackSchedule sched;
    sched.period = r.Double("period", 0.0);
    sched.duty = r.Double("duty", 1.0);
    sched.mean_on = r.Double("meanOn", 0.0);
    sched.mean_off = r.Double("meanOff", 0.0);
    sched.trigger_edge = r.OptionalString("triggerEdge").value_or("");
    sched.trigger_spacing_below = r.Double("triggerSpacingBelow", -1.0);
    sched.trigger_speed_below = r.Double("triggerSpeedBelow", -1.0);
    sched.duration = r.Double("duration", 0.0);
    const bool periodic = r.Has("period") || r.Has("duty");
    const bool random = r.Has("meanOn") || r.Has("meanOff");
    const bool triggered = r.Has("triggerEdge") || r.Has("triggerSpacingBelow") ||
                           r.Has("triggerSpeedBelow") || r.Has("duration");
    if (periodic + random + triggered > 1) {
      r.Fail("mixes schedule kinds: use period/duty, or meanOn/meanOff, or trigger*/duration");
    }
    if (periodic && !(sched.period > 0.0 && sched.duty > 0.0 && sched.duty <= 1.0)) {
      r.Fail("period=" + FormatNumber(sched.period) + " duty=" + FormatNumber(sched.duty) +
             ": expected period > 0 and duty in (0, 1]");
    }
    // AttackActivation draws every switch: means below SUMO's 1 ms time resolution switch
    // unseen many times per step, and meanOn="1e-300" would never finish
    // (tests/fuzz/regressions/attacks/random_tiny_mean.xml).
    constexpr double kMinMean = 1e-3;  // [s]
    if (random && !(sched.mean_on >= kMinMean && sched.mean_off >= kMinMean)) {
      r.Fail("meanOn=" + FormatNumber(sched.mean_on) + " meanOff=" + FormatNumber(sched.mean_off) +
             ": expected both >= 0.001 [s] (SUMO's time resolution)");
    }
    if (triggered) {
      if (!(sched.duration > 0.0)) r.Fail("a triggered attack needs duration > 0 [s]");
      if (sched.trigger_edge.empty() && sched.trigger_spacing_below < 0.0 &&
          sched.trigger_speed_below < 0.0) {
        r.Fail("a triggered attack needs triggerEdge, triggerSpacingBelow or triggerSpeedBelow");
      }
    }
    const bool needs_window = !triggered && !random;
    TimeWindow w{needs_window ? r.Double("begin") : r.Double("begin", 0.0),
                 r.Has("end") ? r.Double("end") : std::numeric_limits<double>::infinity()};
    if (needs_window && !r.Has("end")) r.Fail("is missing the required attribute 'end'");
    if (!(w.end > w.begin)) {
      r.Fail("end=" + FormatNumber(w.end) + " must be greater than begin=" + FormatNumber(w.begin));
    }

    // Targets: exactly one selector.
    AttackTargets tg;
    const int selectors = r.Has("vehicles") + r.Has("vType") + r.Has("share") + r.Has("count");
    if (selectors != 1) {
      r.Fail("needs exactly one target: vehicles=\"ids\", vType, share or count (has " +
             std::to_string(selectors) + ")");
    }
    std::vector<std::string> vehicles;
    if (r.Has("vehicles")) vehicles = r.IdList("vehicles");
    tg.vtype = r.OptionalString("vType").value_or("");
    tg.share = r.Double("share", -1.0);
    if (r.Has("share") && !(tg.share >= 0.0 && tg.share <= 1.0)) {
      r.Fail("share=" + FormatNumber(tg.share) + ", expected a fraction in [0, 1]");
    }
    tg.count = r.Integer("count", -1);
    if (r.Has("count") && tg.count < 0) r.Fail("count=" + std::to_string(tg.count) + ", expected >= 0");
    tg.seed = r.Integer("seed", 0);
    sched.seed = tg.seed;
    if (r.Has("seed") && !r.Has("share") && !random) {
      r.Fail("seed is only meaningful with share or meanOn/meanOff");
    }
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
    set.attacks.push_back(std::make_unique<SensorAttack>(id, type, std::move(g1), std::move(g2),
                                                         w, std::move(vehicles)));
    set.attacks.back()->SetTargets(tg);
    set.attacks.back()->SetSchedule(sched);
    set.where.push_back(r.Where());
  }
  return set;
}

}  // namespace accattack
