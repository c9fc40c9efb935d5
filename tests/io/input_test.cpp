// Hostile but realistic inputs against the real binary (issue 19): text that is not UTF-8,
// malformed XML, endless files, values outside their ranges and ids that CSV must quote. Each
// is refused with file:line and exit 2 before any output folder exists, or, for what SUMO and
// the system hand over, written so that it reads back exactly.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include <set>

#include "test_util.h"

namespace accattack {
namespace {

namespace fs = std::filesystem;
using testing::CsvTable;
using testing::PaperDir;
using testing::Q;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCli;
using testing::RunShell;
using testing::TempDir;
using testing::WriteText;

// The paper experiment with its files named by absolute path, `edit` applied.
std::string PaperExperiment(const std::string& from = "", const std::string& to = "") {
  std::string xml = ReadText(PaperDir() / "experiment.xml");
  xml.replace(xml.find("paper.sumocfg"), 13, (PaperDir() / "paper.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (PaperDir() / "attacks" / "baseline.xml").string());
  if (!from.empty()) xml.replace(xml.find(from), from.size(), to);
  return xml;
}

// Nothing of a run was left in `dir`: no run folder, no run.partial-PID.
void ExpectNoRunFolder(const TempDir& dir) {
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_NE(e.path().filename().string().rfind("run", 0), 0u) << "left behind: " << e.path();
  }
}

// `args` (with --out DIR/run appended for run) fails with exit 2 and `message`, writing nothing.
void ExpectRefused(const TempDir& dir, const std::string& args, const std::string& message) {
  const bool run = args.rfind("run ", 0) == 0;
  const auto r = RunCli(args + (run ? " --no-progress --out " + Q(dir / "run") : std::string()));
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  ExpectNoRunFolder(dir);
}

const char* kAttack =
    "<attacks>\n<attack id=\"@ID@\" type=\"additive\" spacing=\"-0.9*s\" vehicles=\"v2\" "
    "begin=\"50\" end=\"80\"/>\n</attacks>\n";

std::string AttackWithId(const std::string& id) {
  std::string xml = kAttack;
  return xml.replace(xml.find("@ID@"), 4, id);
}

TEST(Input, TextThatIsNotUtf8IsRefusedBeforeAnyFolder) {
  TempDir dir("input");
  const std::string run = "run " + Q(PaperDir() / "experiment.xml") + " --attacks ";
  WriteText(dir / "latin1.xml", AttackWithId("caf\xe9"));
  ExpectRefused(dir, run + Q(dir / "latin1.xml"), "latin1.xml:2: byte 0xE9 is not UTF-8");
  ExpectRefused(dir, "check " + Q(dir / "latin1.xml") + " --json",
                "latin1.xml:2: byte 0xE9 is not UTF-8");
  WriteText(dir / "ff.xml", AttackWithId("a\xff"));
  ExpectRefused(dir, run + Q(dir / "ff.xml"), "ff.xml:2: byte 0xFF is not UTF-8");
  WriteText(dir / "surrogate.xml", AttackWithId("a&#xD800;"));
  ExpectRefused(dir, run + Q(dir / "surrogate.xml"),
                "surrogate.xml:2: <attack> attribute id: character reference &#xD800; names a "
                "character XML forbids");
  ExpectRefused(dir, "check " + Q(dir / "surrogate.xml") + " --json", "surrogate.xml:2:");
}

TEST(Input, MalformedXmlIsRefused) {
  TempDir dir("input");
  const std::string run = "run " + Q(PaperDir() / "experiment.xml") + " --attacks ";
  WriteText(dir / "roots.xml", AttackWithId("a") + "<attacks/>\n");
  ExpectRefused(dir, run + Q(dir / "roots.xml"), "roots.xml:4: second root element <attacks>");
  WriteText(dir / "nul.xml", AttackWithId("ab&#0;cd"));
  ExpectRefused(dir, run + Q(dir / "nul.xml"),
                "nul.xml:2: <attack> attribute id: character reference &#0; names a character XML "
                "forbids");
  WriteText(dir / "e.xml", PaperExperiment() + "<experiment/>\n");
  ExpectRefused(dir, "run " + Q(dir / "e.xml"), "e.xml:");
  ExpectRefused(dir, "run " + Q(dir / "e.xml"), ": second root element <experiment>");
}

TEST(Input, EndlessFilesAreCutAt64MiB) {
  TempDir dir("input");
  // Bounded memory, so that a binary without the cap fails here instead of eating the machine.
  // AddressSanitizer reserves terabytes of address space for its shadow memory at start, so
  // under it the bound is left to the plain build's run of this test.
#if defined(__SANITIZE_ADDRESS__)
  const std::string limit;
#else
  const std::string limit = "ulimit -v 4000000; ";
#endif
  const std::string cap = "larger than 64 MiB, more than an acc-attack file ever holds";
  auto r = RunShell(limit + "'" ACC_ATTACK_BINARY "' check /dev/zero");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot read /dev/zero: " + cap), std::string::npos) << r.output;
  r = RunShell(limit + "'" ACC_ATTACK_BINARY "' run " + Q(PaperDir() / "experiment.xml") +
               " --attacks /dev/zero --no-progress --out " + Q(dir / "run"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(cap), std::string::npos) << r.output;
  ExpectNoRunFolder(dir);
  // A FIFO that a writer keeps filling (read as it comes: opened once).
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  // The writer's own output goes to /dev/null: blocked in open() until a reader comes, it would
  // otherwise hold this shell's output pipe open after a binary that never opened the FIFO.
  r = RunShell(limit + "(yes '<!-- filler -->' > " + Q(dir / "fifo") + " 2>/dev/null &) >/dev/null 2>&1; '" +
               ACC_ATTACK_BINARY + "' check " + Q(dir / "fifo"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("fifo: " + cap), std::string::npos) << r.output;
}

TEST(Input, ValuesOutsideTheirRangesAreRefusedBeforeAnyFolder) {
  TempDir dir("input");
  const std::string exp = "run " + Q(PaperDir() / "experiment.xml");
  ExpectRefused(dir, exp + " --trajectory-period 1e308",
                "--trajectory-period 1e+308: expected >= 0 and <= 200 [s] (0: every step)");
  ExpectRefused(dir, exp + " --trajectory-period nan",
                "--trajectory-period nan: expected >= 0 and <= 200 [s]");
  ExpectRefused(dir, exp + " --end 1e20", "--end 1e+20: expected > 0 and <= 1e+09 [s]");
  ExpectRefused(dir, "check " + Q(PaperDir() / "attacks" / "case3.xml") + " --s-range 0.5 1e308",
                "--s-range 0.5 1e+308: expected LO and HI >= 0 and <= 10000 [m]");
  ExpectRefused(dir, "check " + Q(PaperDir() / "attacks" / "case3.xml") + " --dv-range -1e308 1",
                "--dv-range -1e+308 1: expected LO and HI >= -100 and <= 100 [m/s]");
  ExpectRefused(dir, "check " + Q(PaperDir() / "attacks" / "case3.xml") + " --speed 1e308",
                "check: --speed = 1e+308, expected a finite number >= 0 and <= 100 [m/s]");
  // In the experiment: they used to reach SUMO and come back as SUMO's text, without file:line.
  const int sumo_line = 8;  // <sumo .../> in scenarios/paper/experiment.xml
  for (const auto& [from, to, message] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"step-length=\"0.1\"", "step-length=\"1e308\"",
            "<sumo> step-length=1e+308, expected >= 0.001 and <= 10 [s]"},
           {"step-length=\"0.1\"", "step-length=\"1e-320\"",
            "<sumo> step-length=1e-320, expected >= 0.001 and <= 10 [s]"},
           {"end=\"200\"", "end=\"1e20\"", "<sumo> end=1e+20, expected > 0 and <= 1e+09 [s]"},
           {"referenceSpeed=\"21\"", "referenceSpeed=\"-1\"",
            "<metrics> referenceSpeed=-1, expected >= 0 and <= 100 [m/s]"}}) {
    WriteText(dir / "e.xml", PaperExperiment(from, to));
    const int line = from == "referenceSpeed=\"21\"" ? sumo_line + 6 : sumo_line;
    ExpectRefused(dir, "run " + Q(dir / "e.xml"), "e.xml:" + std::to_string(line) + ": " + message);
  }
}

TEST(Input, NegativeAsvBeginIsFoundAtLoad) {
  TempDir dir("input");
  WriteText(dir / "e.xml", PaperExperiment("asvBegin=\"50\"", "asvBegin=\"-1\""));
  // It used to be found after the whole simulation, without file:line.
  ExpectRefused(dir, "run " + Q(dir / "e.xml"),
                "e.xml:14: <metrics> asvBegin=-1, expected >= 0 and < 200 [s]");
}

TEST(Input, SystemTextThatIsNotUtf8CannotAbortARun) {
  // The command line (here a folder name with the byte 0xFF) goes into summary.json: it is
  // written with U+FFFD instead of aborting in nlohmann::json (type_error.316).
  TempDir dir("input");
  const fs::path odd = dir / "p\xff";
  fs::create_directories(odd);
  WriteText(odd / "e.xml", PaperExperiment());
  const auto r = RunCli("run " + Q(odd / "e.xml") + " --engine ode --no-progress --out " +
                        Q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(ReadText(dir / "out" / "summary.json"));  // valid UTF-8
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_NE(j["command"].get<std::string>().find("p\xef\xbf\xbd/e.xml"), std::string::npos)
      << j["command"];
}

// A copy of the paper scenario whose ids need quoting in CSV: vehicle v3 is 'v,3"x' (the ODE
// engine reads the route file itself; SUMO refuses such vehicle ids), the attack id holds a
// comma, a quote and a line break.
fs::path OddIdScenario(const TempDir& dir) {
  const fs::path sc = dir / "sc";
  fs::create_directories(sc);
  for (const char* f : {"paper.sumocfg", "paper.net.xml"}) fs::copy_file(PaperDir() / f, sc / f);
  std::string routes = ReadText(PaperDir() / "paper.rou.xml");
  routes.replace(routes.find("id=\"v3\""), 7, "id=\"v,3&quot;x\"");
  WriteText(sc / "paper.rou.xml", routes);
  WriteText(sc / "a.xml", AttackWithId("a,&quot;b&#10;c"));
  std::string exp = ReadText(PaperDir() / "experiment.xml");
  exp.replace(exp.find("attacks/baseline.xml"), 20, "a.xml");
  exp.replace(exp.find("asvVehicles=\"v2 v3"), 18, "asvVehicles=\"v2 v,3&quot;x");
  WriteText(sc / "experiment.xml", exp);
  return sc;
}

TEST(Input, CsvFieldsWithCommasQuotesAndLineBreaksReadBack) {
  TempDir dir("input");
  const fs::path sc = OddIdScenario(dir);
  const auto r = RunCli("run " + Q(sc / "experiment.xml") + " --engine ode --no-progress --out " +
                        Q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(ReadText(dir / "out" / "summary.json"));
  const CsvTable t = ReadCsv(dir / "out" / "trajectories.csv");
  EXPECT_EQ(static_cast<long>(t.rows.size()), summary["trajectory_rows"].get<long>());
  std::set<std::string> ids;
  for (const auto& row : t.rows) {
    ASSERT_EQ(row.size(), t.header.size());
    ids.insert(row[t.Column("vehicle")]);
  }
  EXPECT_EQ(ids.count("v,3\"x"), 1u);
  EXPECT_EQ(ids.size(), 10u);
  const CsvTable v = ReadCsv(dir / "out" / "vehicles.csv");
  ASSERT_EQ(v.rows.size(), 10u);
  for (const auto& row : v.rows) {
    ASSERT_EQ(row.size(), v.header.size());
    if (row[v.Column("vehicle")] == "v2") {
      EXPECT_EQ(row[v.Column("attack")], "a,\"b\nc");
    }
  }
  // acc-attack's own reader of trajectories.csv (plot, reproduce) reads it too.
  const auto plot = RunCli("plot " + Q(dir / "out") + " --out " + Q(dir / "figures"));
  EXPECT_EQ(plot.exit_code, 0) << plot.output;
}

}  // namespace
}  // namespace accattack
