// The TraCI transport runs the same controller code as the embedded one: same results.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::ReadText;
using testing::RunCli;
using testing::FreePort;
using testing::Q;
using testing::TempDir;

nlohmann::json WithoutProvenance(nlohmann::json j) {
  for (const char* k : {"command", "transport"}) j.erase(k);
  return j;
}

// The paper experiment with Case 3 and without its ASV metrics (whose window ends at 200 s),
// for runs shorter than the paper's.
void WriteShortPaperExperiment(const std::filesystem::path& file) {
  std::string xml = ReadText(PaperDir() / "experiment.xml");
  xml.replace(xml.find("paper.sumocfg"), 13, (PaperDir() / "paper.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (PaperDir() / "attacks" / "case3.xml").string());
  xml.erase(xml.find("    <metrics"));
  xml += "</experiment>\n";
  testing::WriteText(file, xml);
}

TEST(Traci, EqualsEmbeddedRunExactly) {
  TempDir dir("traci");
  const std::string base = "run " + Q(PaperDir() / "experiment.xml") + " --attacks " +
                           Q(PaperDir() / "attacks" / "case2.xml");
  const auto a = RunCli(base + " --out " + Q(dir / "embedded"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = RunCli(base + " --engine traci --out " + Q(dir / "traci"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(ReadText(dir / "embedded" / "trajectories.csv"),
            ReadText(dir / "traci" / "trajectories.csv"));
  const auto ja = nlohmann::json::parse(ReadText(dir / "embedded" / "summary.json"));
  const auto jb = nlohmann::json::parse(ReadText(dir / "traci" / "summary.json"));
  EXPECT_EQ(ja["transport"], "embedded");
  EXPECT_EQ(jb["transport"], "traci");
  EXPECT_EQ(WithoutProvenance(ja), WithoutProvenance(jb));
}

// libtraci 1.15 returns no collisions from Simulation::getCollisions: the adapter pairs SUMO's
// colliding vehicles itself. Case 6 has two rear-ends (v2 hits v1, v3 hits v2).
TEST(Traci, ReportsTheCollisionsEmbeddedSumoReports) {
  TempDir dir("traci");
  const std::string base = "run " + Q(PaperDir() / "experiment.xml") + " --attacks " +
                           Q(PaperDir() / "attacks" / "case6.xml");
  const auto a = RunCli(base + " --out " + Q(dir / "embedded"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = RunCli(base + " --engine traci --out " + Q(dir / "traci"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto ja = nlohmann::json::parse(ReadText(dir / "embedded" / "summary.json"));
  const auto jb = nlohmann::json::parse(ReadText(dir / "traci" / "summary.json"));
  ASSERT_EQ(ja["collisions"].size(), 2u) << ja["collisions"].dump();
  EXPECT_EQ(ja["collisions"][0]["collider"], "v2");
  EXPECT_EQ(ja["collisions"][0]["victim"], "v1");
  EXPECT_EQ(ja["collisions"], jb["collisions"]);
  EXPECT_EQ(WithoutProvenance(ja), WithoutProvenance(jb));
}

TEST(Traci, ConnectsToARunningSumoServer) {
  TempDir dir("connect");
  const std::string base = "run " + Q(PaperDir() / "experiment.xml") + " --attacks " +
                           Q(PaperDir() / "attacks" / "case3.xml") + " --end 120";
  WriteShortPaperExperiment(dir / "e.xml");
  const auto embedded = RunCli("run " + Q(dir / "e.xml") + " --end 120 --out " + Q(dir / "embedded"));
  ASSERT_EQ(embedded.exit_code, 0) << embedded.output;

  // The user starts SUMO with the options acc-attack would pass itself.
  const int port = FreePort();
  const std::string server =
      "sumo -c " + Q(PaperDir() / "paper.sumocfg") + " --remote-port " + std::to_string(port) +
      " --step-length 0.1 --begin 0 --end 121 --seed 42 --collision.mingap-factor 0"
      " --collision.action warn --no-step-log true --no-warnings true > " + Q(dir / "sumo.log") +
      " 2>&1 &";
  ASSERT_EQ(std::system(server.c_str()), 0);
  const auto r = RunCli("run " + Q(dir / "e.xml") + " --end 120 --engine traci --connect localhost:" +
                        std::to_string(port) + " --out " + Q(dir / "connected"));
  ASSERT_EQ(r.exit_code, 0) << r.output << ReadText(dir / "sumo.log");
  EXPECT_EQ(ReadText(dir / "embedded" / "trajectories.csv"),
            ReadText(dir / "connected" / "trajectories.csv"));
}

// acc-attack as one of two TraCI clients of one SUMO server (--num-clients 2): the other is a
// Python observer written with sumo-tools' traci package, stepping along and reading speeds.
// acc-attack's run is the embedded run, row for row.
TEST(Traci, RunsBesideAnotherTraciClient) {
  TempDir dir("two-clients");
  WriteShortPaperExperiment(dir / "e.xml");
  const auto embedded = RunCli("run " + Q(dir / "e.xml") + " --end 120 --out " + Q(dir / "embedded"));
  ASSERT_EQ(embedded.exit_code, 0) << embedded.output;

  const int port = FreePort();
  testing::WriteText(dir / "observer.py",
                     "import sys\n"
                     "sys.path.insert(0, '/usr/share/sumo/tools')\n"
                     "import traci\n"
                     "traci.init(int(sys.argv[1]), numRetries=60)\n"
                     "traci.setOrder(2)\n"
                     "steps, seen = 0, 0\n"
                     "while traci.simulation.getTime() < 120.95:\n"  // SUMO serves past --end
                     "    traci.simulationStep()\n"
                     "    seen = max(seen, len(traci.vehicle.getIDList()))\n"
                     "    steps += 1\n"
                     "traci.close()\n"
                     "print(steps, seen)\n");
  const std::string server =
      "sumo -c " + Q(PaperDir() / "paper.sumocfg") + " --remote-port " + std::to_string(port) +
      " --num-clients 2 --step-length 0.1 --begin 0 --end 121 --seed 42"
      " --collision.mingap-factor 0 --collision.action warn --no-step-log true"
      " --no-warnings true > " + Q(dir / "sumo.log") + " 2>&1 &";
  ASSERT_EQ(std::system(server.c_str()), 0);
  const std::string observer = "/usr/bin/python3 " + Q(dir / "observer.py") + " " +
                               std::to_string(port) + " > " + Q(dir / "observer.out") + " 2>&1 &";
  ASSERT_EQ(std::system(observer.c_str()), 0);
  const auto r = RunCli("run " + Q(dir / "e.xml") + " --end 120 --engine traci --connect localhost:" +
                        std::to_string(port) + " --client-order 1 --out " + Q(dir / "connected"));
  ASSERT_EQ(r.exit_code, 0) << r.output << ReadText(dir / "sumo.log");
  EXPECT_EQ(ReadText(dir / "embedded" / "trajectories.csv"),
            ReadText(dir / "connected" / "trajectories.csv"));
  // The observer stepped with it to the server's end and saw the 10 vehicles.
  std::string out;
  for (int i = 0; i < 100 && (out = ReadText(dir / "observer.out")).find(' ') == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  long steps = 0, seen = 0;
  ASSERT_EQ(std::sscanf(out.c_str(), "%ld %ld", &steps, &seen), 2) << out;
  EXPECT_GE(steps, 1200) << out;
  EXPECT_EQ(seen, 10) << out;
}

TEST(Traci, ClientOrderNeedsConnect) {
  const auto r = RunCli("run " + Q(PaperDir() / "experiment.xml") + " --engine traci --client-order 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--client-order applies to"), std::string::npos) << r.output;
}

TEST(Traci, BadConnectSpecIsRejected) {
  const auto r = RunCli("run " + Q(PaperDir() / "experiment.xml") + " --engine traci --connect nohost");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected HOST:PORT"), std::string::npos) << r.output;
  const auto g = RunCli("run " + Q(PaperDir() / "experiment.xml") + " --gui");
  EXPECT_EQ(g.exit_code, 2) << g.output;
}

}  // namespace
}  // namespace accattack
