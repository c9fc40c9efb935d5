#include "io/attack_loader.h"

#include <set>

#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

const SensorAttack* AttackSet::ForVehicle(const std::string& vehicle) const {
  for (const auto& a : attacks) {
    for (const auto& v : a->vehicles()) {
      if (v == vehicle) return a.get();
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
                    {"id", "type", "spacing", "relativeSpeed", "vehicles", "begin", "end"});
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
    if (!g1 && !g2) r.Fail("falsifies nothing: give spacing=\"g1(s)\" and/or relativeSpeed=\"g2(dv)\"");
    TimeWindow w{r.Double("begin"), r.Double("end")};
    if (!(w.end > w.begin)) {
      r.Fail("end=" + FormatNumber(w.end) + " must be greater than begin=" + FormatNumber(w.begin));
    }
    auto vehicles = r.IdList("vehicles");
    for (const auto& v : vehicles) {
      auto [it, fresh] = vehicle_owner.emplace(v, set.attacks.size());
      if (!fresh) {
        r.Fail("vehicle '" + v + "' is already attacked by '" + set.attacks[it->second]->id() +
               "' (" + set.where[it->second] + "); at most one attack per vehicle");
      }
    }
    set.attacks.push_back(std::make_unique<SensorAttack>(id, type, std::move(g1), std::move(g2),
                                                         w, std::move(vehicles)));
    set.where.push_back(r.Where());
  }
  return set;
}

}  // namespace accattack
