// Real SUMO scenarios as they are (issue 11): every config that Debian's sumo-tools installs
// under /usr/share/sumo/tools/game/ runs, in place, with a generic experiment around it: 20 %
// ACC (OVRV, supervisor="sumo"), a stealthy campaign on half of them, 150 s. Each must finish
// complete, with finite network metrics where vehicles drove, a plausible fuel use, and without
// adding a file to the scenario's folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "test_util.h"

namespace accattack {
namespace {

namespace fs = std::filesystem;
using testing::Q;
using testing::ReadText;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

const fs::path kGame = "/usr/share/sumo/tools/game";

std::vector<fs::path> GameConfigs() {
  std::vector<fs::path> out;
  if (!fs::is_directory(kGame)) return out;
  for (const auto& e : fs::recursive_directory_iterator(kGame)) {
    if (e.path().extension() == ".sumocfg") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Every file under a folder with its size and modification time.
std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    // Python's byte-code cache of the game's own scripts is not the scenario.
    if (e.path().string().find("__pycache__") != std::string::npos) continue;
    std::string line = e.path().string();
    if (e.is_regular_file()) {
      line += " " + std::to_string(e.file_size()) + " " +
              std::to_string(e.last_write_time().time_since_epoch().count());
    }
    out.insert(line);
  }
  return out;
}

TEST(GameScenarios, SumoToolsInstallsFifteenConfigs) {
  EXPECT_EQ(GameConfigs().size(), 15u) << "is Debian's sumo-tools installed?";
}

class GameScenario : public ::testing::TestWithParam<fs::path> {};

TEST_P(GameScenario, RunsInPlaceWithPlausibleNetworkMetrics) {
  const fs::path cfg = GetParam();
  TempDir dir("game");
  WriteText(dir / "attacks.xml",
            "<attacks>\n"
            "  <attack id=\"stealthy\" type=\"additive\" spacing=\"-0.5*s\" "
            "relativeSpeed=\"-0.5*dv\" share=\"0.5\" seed=\"3\" begin=\"30\" end=\"120\"/>\n"
            "</attacks>\n");
  WriteText(dir / "experiment.xml",
            "<experiment>\n"
            "  <sumo config=\"" + cfg.string() + "\" step-length=\"0.1\" end=\"150\" seed=\"42\"/>\n"
            "  <controller id=\"ovrv\" model=\"OVRV\" speedMax=\"30\" sensorRange=\"200\" "
            "supervisor=\"sumo\"/>\n"
            "  <acc share=\"0.2\" seed=\"7\" controller=\"ovrv\"/>\n"
            "  <attacks file=\"attacks.xml\"/>\n"
            "  <output trajectories=\"acc\" period=\"1\"/>\n"
            "</experiment>\n");
  const fs::path scenario_dir = cfg.parent_path();
  const auto before = Listing(scenario_dir);
  const auto r = RunCli("run " + Q(dir / "experiment.xml") + " --out " + Q(dir / "run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Listing(scenario_dir), before) << "the run changed " << scenario_dir;

  const auto j = nlohmann::json::parse(ReadText(dir / "run" / "summary.json"));
  EXPECT_TRUE(j["complete"].get<bool>());
  const auto& net = j["network"];
  const long departed = net["vehicles_departed"].get<long>();
  const double km = net["distance_total_km"].get<double>();
  if (departed > 0) {
    for (const char* key : {"speed_mean_mps", "fuel_total_l", "distance_total_km",
                            "fuel_l_per_vehicle_km", "throughput_vph"}) {
      ASSERT_TRUE(net[key].is_number()) << key << " = " << net[key] << " with " << departed
                                        << " vehicles";
      EXPECT_TRUE(std::isfinite(net[key].get<double>())) << key;
    }
    if (departed > 1) {
      EXPECT_TRUE(net["speed_std_mps"].is_number());
    }
    if (net["vehicles_arrived"].get<long>() > 0) {
      EXPECT_TRUE(net["mean_travel_time_s"].is_number());
    }
    EXPECT_GT(net["fuel_total_l"].get<double>(), 0.0);
  }
  if (km >= 5.0) {
    const double per_km = net["fuel_l_per_vehicle_km"].get<double>();
    EXPECT_GE(per_km, 0.02) << km << " km";
    EXPECT_LE(per_km, 0.5) << km << " km";
  }
  // Every vehicle's fuel is finite and far below a tank per minute.
  for (const auto& [id, litres] : j["fuel_l"].items()) {
    ASSERT_TRUE(litres.is_number()) << id;
    EXPECT_LT(litres.get<double>(), 1.0) << id << " in 150 s";
  }
  // Supervisor figures belong to supervised vehicles only.
  EXPECT_EQ(net["supervised_acc_vehicles"], net["acc_vehicles"]);
  EXPECT_EQ(net["sumo_overrides"].get<long>(), 0);
}

std::string Name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string n = fs::relative(info.param, kGame).replace_extension().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(SumoTools, GameScenario, ::testing::ValuesIn(GameConfigs()), Name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(GameScenario);

}  // namespace
}  // namespace accattack
