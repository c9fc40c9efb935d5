// sumo-gui shows who is attacked, who is caught and who drives a fallback: controlled vehicles
// are coloured by their state (docs/engines.md#sumo-gui-colours). Real sumo-gui under Xvfb takes
// a snapshot at 60 s, inside the paper's attack window (50-80 s), with the view on vehicle 2;
// the test counts the pixels of each state's colour in the PNG.
#include <gtest/gtest.h>
#include <png.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::Q;
using testing::ReadText;
using testing::RunCli;
using testing::RunShell;
using testing::TempDir;
using testing::WriteText;

// The colours of SumoEngine::Mark (Okabe-Ito).
constexpr std::array<int, 3> kAttacked{213, 94, 0};
constexpr std::array<int, 3> kAlarm{0, 114, 178};
constexpr std::array<int, 3> kFallback{204, 121, 167};

struct Counts {
  long attacked = 0, alarm = 0, fallback = 0, pixels = 0;
};

Counts CountColours(const std::filesystem::path& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_file(&image, png.c_str()), 0) << png << ": " << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<png_byte> px(PNG_IMAGE_SIZE(image));
  EXPECT_NE(png_image_finish_read(&image, nullptr, px.data(), 0, nullptr), 0) << image.message;
  Counts c;
  for (size_t i = 0; i + 2 < px.size(); i += 3) {
    const std::array<int, 3> p{px[i], px[i + 1], px[i + 2]};
    ++c.pixels;
    c.attacked += p == kAttacked;
    c.alarm += p == kAlarm;
    c.fallback += p == kFallback;
  }
  return c;
}

// Vehicle 2's position at 60 s in an embedded run of the same experiment (TraCI gives the same
// trajectories: Traci.EqualsEmbeddedRunExactly).
double PositionAt60(const TempDir& dir, const std::string& experiment, const std::string& attack) {
  const auto r = RunCli("run " + Q(PaperDir() / experiment) + " --attacks " +
                        Q(PaperDir() / "attacks" / attack) + " --out " + Q(dir / "embedded"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(ReadText(dir / "embedded" / "trajectories.csv"));
  std::string line;
  std::getline(in, line);  // time,vehicle,lane,pos_m,...
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() > 3 && f[1] == "v2" && std::abs(std::stod(f[0]) - 60.0) < 1e-6) return std::stod(f[3]);
  }
  ADD_FAILURE() << "no sample of v2 at 60 s";
  return 0.0;
}

// Runs `experiment` with `attack` over TraCI in sumo-gui under Xvfb and counts the snapshot's
// colours at 60 s.
Counts SnapshotAt60(const std::string& experiment, const std::string& attack) {
  TempDir dir("gui");
  const double x = PositionAt60(dir, experiment, attack);
  const auto png = dir / "snapshot.png";
  // The road runs along x at y = -1.6 (paper.net.xml); zoom 3000 shows about 270 m.
  WriteText(dir / "view.xml", "<viewsettings>\n  <delay value=\"0\"/>\n  <viewport zoom=\"3000\" x=\"" +
                                  std::to_string(x) + "\" y=\"-1.6\"/>\n  <snapshot file=\"" +
                                  png.string() + "\" time=\"60\"/>\n</viewsettings>\n");
  const auto r = RunShell("xvfb-run -a -s '-screen 0 1024x768x24' '" ACC_ATTACK_BINARY "' run " +
                          Q(PaperDir() / experiment) + " --attacks " + Q(PaperDir() / "attacks" / attack) +
                          " --engine traci --gui --gui-settings " + Q(dir / "view.xml") +
                          " --no-progress --out " + Q(dir / "gui") + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (!std::filesystem::exists(png)) {
    ADD_FAILURE() << "sumo-gui wrote no snapshot: " << r.output;
    return {};
  }
  return CountColours(png);
}

TEST(Gui, AttackedVehicleIsVermillionDuringTheAttack) {
  const Counts c = SnapshotAt60("experiment.xml", "case3.xml");
  EXPECT_GT(c.pixels, 10000);
  EXPECT_GT(c.attacked, 5);  // v2, the only attacked vehicle (no detector in experiment.xml)
  EXPECT_EQ(c.alarm, 0);
  EXPECT_EQ(c.fallback, 0);
}

TEST(Gui, AttackFreeRunShowsNoStateColour) {
  const Counts c = SnapshotAt60("experiment.xml", "baseline.xml");
  EXPECT_GT(c.pixels, 10000);
  EXPECT_EQ(c.attacked, 0);
  EXPECT_EQ(c.alarm, 0);
  EXPECT_EQ(c.fallback, 0);
}

TEST(Gui, AlarmedVehicleIsBlueAndAFallbackReddishPurple) {
  // experiment_detect.xml: at 60 s the consistency and cross-check detectors alarm on v2.
  const Counts alarmed = SnapshotAt60("experiment_detect.xml", "case3.xml");
  EXPECT_GT(alarmed.alarm, 5);
  EXPECT_EQ(alarmed.attacked, 0);
  EXPECT_EQ(alarmed.fallback, 0);
  // experiment_mitigate.xml: the cross-check switched v2 to its fallback at 50.8 s.
  const Counts fallback = SnapshotAt60("experiment_mitigate.xml", "case3.xml");
  EXPECT_GT(fallback.fallback, 5);
  EXPECT_EQ(fallback.attacked, 0);
  EXPECT_EQ(fallback.alarm, 0);
}

}  // namespace
}  // namespace accattack
