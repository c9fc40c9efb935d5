// The emergency-brake probe (issue 31, <probe>, docs/experiments.md#probe) on real runs: the
// probed vehicle's speed in trajectories.csv falls by decel * dt per step from `at` down to
// `until`, then holds, on embedded SUMO, TraCI and the ODE engine, whatever drives it (a
// profile, SUMO's IDM, an ACC controller); embedded and TraCI write the same trajectories; bad
// <probe> input is refused with file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;

constexpr double kDt = 0.1;  // experiment.xml's step-length [s]

// experiment.xml (absolute paths) with `extra` inserted before </experiment>.
std::filesystem::path ProbeExperiment(const testing::TempDir& dir, const std::string& name,
                                      const std::string& extra) {
  std::string xml = testing::ReadText(PaperDir() / "experiment.xml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t p = xml.find(from);
    if (p == std::string::npos) throw std::runtime_error("experiment.xml has no " + from);
    xml.replace(p, from.size(), to);
  };
  replace("config=\"paper.sumocfg\"", "config=\"" + (PaperDir() / "paper.sumocfg").string() + "\"");
  replace("file=\"attacks/baseline.xml\"",
          "file=\"" + (PaperDir() / "attacks" / "baseline.xml").string() + "\"");
  replace("</experiment>", extra + "\n</experiment>");
  const auto path = dir / (name + ".xml");
  testing::WriteText(path, xml);
  return path;
}

std::filesystem::path RunProbe(const testing::TempDir& dir, const std::filesystem::path& exp,
                          const std::string& engine, const std::string& attack = "baseline") {
  const auto out = dir / (exp.stem().string() + "-" + engine + "-" + attack);
  const auto res = testing::RunCli("run " + testing::Q(exp) + " --attacks " +
                                   testing::Q(PaperDir() / "attacks" / (attack + ".xml")) +
                                   " --engine " + engine + " --out " + testing::Q(out) +
                                   " --no-progress");
  EXPECT_EQ(res.exit_code, 0) << res.output;
  return out;
}

// (time, speed) of one vehicle, in time order.
std::vector<std::pair<double, double>> Speeds(const std::filesystem::path& run,
                                              const std::string& vehicle) {
  const testing::CsvTable csv = testing::ReadCsv(run / "trajectories.csv");
  const size_t t = csv.Column("time"), id = csv.Column("vehicle"), v = csv.Column("speed_mps");
  std::vector<std::pair<double, double>> out;
  for (const auto& row : csv.rows) {
    if (row[id] == vehicle) out.emplace_back(std::stod(row[t]), std::stod(row[v]));
  }
  return out;
}

// From the first sample at or after `at` (speed v_a there), the speed at n steps later is
// max(until, v_a - decel n dt) to 1e-9; returns how many samples braked (speed strictly falling).
long ExpectProbe(const std::vector<std::pair<double, double>>& s, double at, double decel,
                 double until) {
  size_t a = 0;
  while (a < s.size() && s[a].first < at - 1e-9) ++a;
  EXPECT_LT(a, s.size());
  if (a >= s.size()) return 0;
  const double v_a = s[a].second;
  EXPECT_GT(v_a, until);
  long braking = 0;
  for (size_t k = a; k < s.size(); ++k) {
    const double n = static_cast<double>(k - a);
    const double expected = std::min(v_a, std::max(until, v_a - decel * n * kDt));
    EXPECT_NEAR(s[k].second, expected, 1e-9) << "t = " << s[k].first;
    if (k > a && s[k].second < s[k - 1].second - 1e-12) ++braking;
  }
  return braking;
}

// The paper's leader v1 (a <profile speed="21">) brakes at 8 m/s^2 from 150 s: 21 / 0.8 =
// 26.25, so 27 falling steps (the last one from 0.2 to 0) and standstill from 152.7 s.
TEST(ProbeRun, LeaderBrakesAtDecelOnEveryEngineAndTraciEqualsEmbedded) {
  testing::TempDir dir("probe-leader");
  const auto exp = ProbeExperiment(dir, "leader", "<probe vehicles=\"v1\" at=\"150\" decel=\"8\"/>");
  const auto sumo = RunProbe(dir, exp, "sumo");
  const auto traci = RunProbe(dir, exp, "traci");
  const auto ode = RunProbe(dir, exp, "ode");
  for (const auto& run : {sumo, traci, ode}) {
    const auto v1 = Speeds(run, "v1");
    for (const auto& [t, v] : v1) {
      if (t < 150.0 - 1e-9) EXPECT_EQ(v, 21.0) << run << " t = " << t;  // the profile before
    }
    EXPECT_EQ(ExpectProbe(v1, 150.0, 8.0, 0.0), 27) << run;
    EXPECT_EQ(v1.back().second, 0.0) << run;
  }
  EXPECT_EQ(testing::ReadText(sumo / "trajectories.csv"), testing::ReadText(traci / "trajectories.csv"));
}

// A human IDM vehicle (v5) down to until="5" at 3 m/s^2 from 120.05 s (not a sample: the first
// sample after it, 120.1 s); in another run an ACC vehicle chosen by vType (v2, vType "acc") at
// 4 m/s^2 from 100 s, beyond its vType's emergencyDecel 2.5 (its pipeline's command replaced),
// on SUMO and ODE.
TEST(ProbeRun, HumanAndAccVehiclesBrakeUnderTheProbe) {
  testing::TempDir dir("probe-human");
  const auto human = ProbeExperiment(dir, "human",
                                     "<probe vehicles=\"v5\" at=\"120.05\" decel=\"3\" until=\"5\"/>");
  const auto acc = ProbeExperiment(dir, "acc", "<probe vType=\"acc\" at=\"100\" decel=\"4\"/>");
  for (const std::string engine : {"sumo", "ode"}) {
    // 21 -> 5 at 0.3 m/s per step: 53 steps of 0.3 (to 5.1), one to 5.
    EXPECT_EQ(ExpectProbe(Speeds(RunProbe(dir, human, engine), "v5"), 120.1, 3.0, 5.0), 54) << engine;
    const auto acc_run = RunProbe(dir, acc, engine);
    EXPECT_EQ(ExpectProbe(Speeds(acc_run, "v2"), 100.0, 4.0, 0.0), 53) << engine;  // 21 / 0.4 = 52.5
    EXPECT_EQ(ExpectProbe(Speeds(acc_run, "v1"), 100.0, 0.0, 0.0), 0) << engine;  // not probed
  }
}

// Without <probe> nothing changes: the same file with a probe that never selects a vehicle of
// the run (share 0) writes the same trajectories as the file without it.
TEST(ProbeRun, AProbeSelectingNoVehicleChangesNothing) {
  testing::TempDir dir("probe-none");
  const auto plain = ProbeExperiment(dir, "plain", "");
  const auto none = ProbeExperiment(dir, "none", "<probe share=\"0\" at=\"50\" decel=\"8\"/>");
  for (const std::string engine : {"sumo", "ode"}) {
    EXPECT_EQ(testing::ReadText(RunProbe(dir, plain, engine, "case5") / "trajectories.csv"),
              testing::ReadText(RunProbe(dir, none, engine, "case5") / "trajectories.csv"))
        << engine;
  }
}

// Bad <probe> input: refused before any run, with the file:line of the element and the value.
TEST(ProbeRun, BadProbeInputIsRefusedWithFileAndLine) {
  testing::TempDir dir("probe-bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"8\" brake=\"1\"/>", "brake"},
      {"<probe vehicles=\"v1\" at=\"150\"/>", "decel"},
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"0\"/>", "decel=0"},
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"-8\"/>", "decel=-8"},
      {"<probe vehicles=\"v1\" at=\"200\" decel=\"8\"/>", "at=200"},
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"8\" until=\"-1\"/>", "until=-1"},
      {"<probe vehicles=\"v1\" vType=\"acc\" at=\"150\" decel=\"8\"/>", "exactly one of"},
      {"<probe vehicles=\"v42\" at=\"150\" decel=\"8\"/>", "v42"},
      {"<probe vType=\"truck\" at=\"150\" decel=\"8\"/>", "truck"},
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"8\" seed=\"3\"/>", "seed"},
      {"<probe vehicles=\"v1\" at=\"150\" decel=\"8\"/><probe vehicles=\"v1\" at=\"160\" decel=\"4\"/>",
       "already probed"},
  };
  int i = 0;
  for (const auto& [element, what] : cases) {
    const auto exp = ProbeExperiment(dir, "bad" + std::to_string(i++), element);
    const auto out = dir / ("out" + std::to_string(i));
    const auto res = testing::RunCli("run " + testing::Q(exp) + " --out " + testing::Q(out) +
                                     " --no-progress");
    EXPECT_NE(res.exit_code, 0) << element;
    // The element is on the line of </experiment> in experiment.xml (the last line but one).
    EXPECT_NE(res.output.find(exp.filename().string() + ":"), std::string::npos) << res.output;
    EXPECT_NE(res.output.find(what), std::string::npos) << element << "\n" << res.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << element;
  }
}

// The ODE engine's rk4 and dopri5 integrate between samples and cannot take a command per step.
TEST(ProbeRun, OdeIntegratorsBetweenSamplesRefuseTheProbe) {
  testing::TempDir dir("probe-rk4");
  const auto exp = ProbeExperiment(dir, "leader", "<probe vehicles=\"v1\" at=\"150\" decel=\"8\"/>");
  const auto res = testing::RunCli("run " + testing::Q(exp) + " --engine ode --integrator rk4 --out " +
                                   testing::Q(dir / "out") + " --no-progress");
  EXPECT_NE(res.exit_code, 0);
  EXPECT_NE(res.output.find("leader.xml:"), std::string::npos) << res.output;
  EXPECT_NE(res.output.find("euler"), std::string::npos) << res.output;
}

}  // namespace
}  // namespace accattack
