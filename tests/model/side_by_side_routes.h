#pragma once
// The routes of the side-by-side tests of SUMO's ACC/CACC (docs/laws.md, "Recipe for the
// side-by-side test"): two strings of a leader and 3 followers 45 m apart at 25 m/s on the
// paper's road, 3 km apart. String a ("a0".."a3", vType "sumo") is driven by SUMO's
// `sumo_model`; string b ("b0".."b3", vType "ours", Krauss without noise) by acc-attack.
#include <string>
#include <tuple>

namespace accattack::testing {

inline std::string SideBySideRoutes(const std::string& sumo_model) {
  const std::string common =
      "length=\"5\" minGap=\"2.5\" maxSpeed=\"30\" accel=\"3\" decel=\"5\" emergencyDecel=\"9\" "
      "speedFactor=\"1\" speedDev=\"0\" tau=\"1\" collisionMinGapFactor=\"0\"";
  std::string r = "<routes>\n";
  r += "  <vType id=\"sumo\" carFollowModel=\"" + sumo_model + "\" " + common + "/>\n";
  r += "  <vType id=\"ours\" carFollowModel=\"Krauss\" sigma=\"0\" " + common + "/>\n";
  r += "  <route id=\"r\" edges=\"road\"/>\n";
  for (const auto& [prefix, type, front] :
       {std::tuple{"a", "sumo", 2000.0}, std::tuple{"b", "ours", 5000.0}}) {
    for (int i = 0; i <= 3; ++i) {
      r += "  <vehicle id=\"" + std::string(prefix) + std::to_string(i) + "\" type=\"" + type +
           "\" route=\"r\" depart=\"0\" departPos=\"" + std::to_string(front - i * 45.0) +
           "\" departSpeed=\"25\"/>\n";
    }
  }
  return r + "</routes>\n";
}

}  // namespace accattack::testing
