#include "io/sumo_scenario.h"

#include <algorithm>

#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

bool SumoScenario::Defines(const std::string& vehicle_id) const {
  if (FindVehicle(vehicle_id) != nullptr) return true;
  for (const auto& flow : flow_ids) {
    if (vehicle_id.size() > flow.size() + 1 && vehicle_id.compare(0, flow.size(), flow) == 0 &&
        vehicle_id[flow.size()] == '.' &&
        std::all_of(vehicle_id.begin() + static_cast<long>(flow.size()) + 1, vehicle_id.end(),
                    [](unsigned char c) { return std::isdigit(c) != 0; })) {
      return true;
    }
  }
  return false;
}

const SumoVehicle* SumoScenario::FindVehicle(const std::string& vehicle_id) const {
  for (const auto& v : vehicles) {
    if (v.id == vehicle_id) return &v;
  }
  return nullptr;
}

namespace {
std::map<std::string, std::string> Attributes(const pugi::xml_node& node) {
  std::map<std::string, std::string> out;
  for (const auto& a : node.attributes()) out[a.name()] = a.value();
  return out;
}

void ReadVType(const XmlFile& xml, const pugi::xml_node& node, SumoScenario& sc) {
  SumoVType t{node.attribute("id").value(), Attributes(node), xml.Where(node)};
  for (const auto& child : node.children()) {
    // <carFollowing-IDM .../> children hold car-following parameters too.
    for (const auto& a : child.attributes()) t.attributes[a.name()] = a.value();
  }
  sc.vtypes[t.id] = std::move(t);
}

// A route file (<routes>) or an additional file (<additional>): vehicles, flows, vTypes.
void ReadRoutes(const XmlFile& xml, SumoScenario& sc) {
  const pugi::xml_node root = xml.DocumentElement();
  if (std::string(root.name()) != "routes" && std::string(root.name()) != "additional") {
    throw InvalidInput(xml.Where(root) + ": <" + root.name() +
                       "> is not a SUMO route or additional file");
  }
  std::map<std::string, std::vector<std::string>> routes;
  for (const auto& node : root.children()) {
    const std::string name = node.name();
    if (name == "vTypeDistribution") {
      // The distribution is a type too; its members are vTypes.
      sc.vtypes[node.attribute("id").value()] =
          SumoVType{node.attribute("id").value(), Attributes(node), xml.Where(node)};
      for (const auto& member : node.children("vType")) ReadVType(xml, member, sc);
    } else if (name == "vType") {
      ReadVType(xml, node, sc);
    } else if (name == "route") {
      routes[node.attribute("id").value()] = SplitIds(node.attribute("edges").value());
    } else if (name == "vehicle" || name == "trip") {
      SumoVehicle v;
      v.id = node.attribute("id").value();
      v.type = node.attribute("type") ? node.attribute("type").value() : "DEFAULT_VEHTYPE";
      v.attributes = Attributes(node);
      v.where = xml.Where(node);
      if (const auto inner = node.child("route")) {
        v.route_edges = SplitIds(inner.attribute("edges").value());
      } else if (const auto r = node.attribute("route")) {
        const auto it = routes.find(r.value());
        if (it != routes.end()) v.route_edges = it->second;
      } else if (name == "trip") {
        v.route_edges = {node.attribute("from").value(), node.attribute("to").value()};
      }
      sc.vehicles.push_back(std::move(v));
    } else if (name == "flow") {
      sc.flow_ids.push_back(node.attribute("id").value());
    }
  }
}
}  // namespace

SumoScenario LoadSumoScenario(const std::filesystem::path& sumocfg) {
  if (!std::filesystem::is_regular_file(sumocfg)) {
    throw InvalidInput("SUMO config " + sumocfg.string() + " does not exist");
  }
  const XmlFile cfg = XmlFile::Load(sumocfg);
  const pugi::xml_node root = cfg.DocumentElement();
  if (std::string(root.name()) != "configuration" &&
      std::string(root.name()) != "sumoConfiguration") {
    throw InvalidInput(cfg.Where(root) + ": <" + root.name() +
                       "> is not a SUMO configuration (expected <configuration>)");
  }
  SumoScenario sc;
  sc.config = sumocfg;
  const pugi::xml_node input = root.child("input");
  const auto value_of = [&](const char* option) -> std::string {
    const pugi::xml_node n = input.child(option);
    return n ? n.attribute("value").value() : "";
  };
  const std::string net = value_of("net-file");
  if (net.empty()) throw InvalidInput(cfg.Where(root) + ": SUMO config names no <net-file>");
  sc.net_file = cfg.Resolve(net);
  if (!std::filesystem::is_regular_file(sc.net_file)) {
    throw InvalidInput(cfg.Where(input.child("net-file")) + ": net-file " + sc.net_file.string() +
                       " does not exist");
  }
  for (const auto& af : SplitIds(value_of("additional-files"), ", \t\r\n")) {
    const auto path = cfg.Resolve(af);
    if (!std::filesystem::is_regular_file(path)) {
      throw InvalidInput(cfg.Where(input.child("additional-files")) + ": additional file " +
                         path.string() + " does not exist");
    }
    sc.additional_files.push_back(path);
    ReadRoutes(XmlFile::Load(path), sc);
  }
  for (const auto& rf : SplitIds(value_of("route-files"), ", \t\r\n")) {
    const auto path = cfg.Resolve(rf);
    if (!std::filesystem::is_regular_file(path)) {
      throw InvalidInput(cfg.Where(input.child("route-files")) + ": route file " + path.string() +
                         " does not exist");
    }
    sc.route_files.push_back(path);
    ReadRoutes(XmlFile::Load(path), sc);
  }
  return sc;
}

}  // namespace accattack
