// `acc-attack reproduce` and `plot` end to end on real SUMO and real gnuplot: every figure is
// a valid PNG/SVG of the stated size and report.md carries the runs' own numbers.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::ReadText;
using testing::RunCli;
using testing::FreePort;
using testing::Q;
using testing::TempDir;

// Width and height from a PNG's IHDR chunk; {0, 0} if the file is not a PNG.
std::pair<unsigned, unsigned> PngSize(const std::filesystem::path& p) {
  const std::string b = ReadText(p);
  static const std::string kMagic = "\x89PNG\r\n\x1a\n";
  if (b.size() < 24 || b.compare(0, 8, kMagic) != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](size_t at) {
    return (unsigned(uint8_t(b[at])) << 24) | (unsigned(uint8_t(b[at + 1])) << 16) |
           (unsigned(uint8_t(b[at + 2])) << 8) | unsigned(uint8_t(b[at + 3]));
  };
  return {be32(16), be32(20)};
}

// Width attribute of the root <svg> element, 0 if none.
unsigned SvgWidth(const std::filesystem::path& p) {
  const std::string s = ReadText(p);
  const size_t svg = s.find("<svg");
  if (svg == std::string::npos || s.find("</svg>") == std::string::npos) return 0;
  const size_t w = s.find("width=\"", svg);
  if (w == std::string::npos) return 0;
  return static_cast<unsigned>(std::stoul(s.substr(w + 7)));
}

void ExpectFigure(const std::filesystem::path& base) {
  const auto [w, h] = PngSize(base.string() + ".png");
  EXPECT_GE(w, 1200u) << base;
  EXPECT_GT(h, 0u) << base;
  EXPECT_GE(SvgWidth(base.string() + ".svg"), 1200u) << base;
}

std::string Fixed(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

TEST(Reproduce, PaperFiguresAndReport) {
  TempDir dir("reproduce");
  const auto r = RunCli("reproduce " + Q(PaperDir()) + " --out " + Q(dir / "paper"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto fig = dir / "paper" / "figures";
  const char* cases[] = {"baseline", "case1", "case2", "case3", "case4", "case5", "case6"};
  for (const char* c : cases) {
    ExpectFigure(fig / (std::string("speed_") + c));
    ExpectFigure(fig / (std::string("displacement_") + c));
  }
  for (const char* f : {"speed_panel", "displacement_panel", "asv", "fuel"}) ExpectFigure(fig / f);

  const std::string report = ReadText(dir / "paper" / "report.md");
  for (const char* c : cases) {
    const auto s = nlohmann::json::parse(ReadText(dir / "paper" / c / "summary.json"));
    const std::string row_start = std::string("| ") + c + " | ";
    const size_t at = report.find(row_start);
    ASSERT_NE(at, std::string::npos) << c;
    const std::string row = report.substr(at, report.find('\n', at) - at);
    EXPECT_NE(row.find("| " + Fixed("%.4f", s["asv_mps"].get<double>()) + " |"), std::string::npos)
        << row;
    EXPECT_NE(row.find("| " + Fixed("%.4f", s["fuel_l"]["v2"].get<double>()) + " |"),
              std::string::npos)
        << row;
    EXPECT_NE(row.find("| " + Fixed("%.4f", s["fuel_mean_l"].get<double>()) + " |"),
              std::string::npos)
        << row;
    EXPECT_NE(row.find("| " + Fixed("%.3f", s["speed_min_mps"]["v2"].get<double>()) + " |"),
              std::string::npos)
        << row;
    EXPECT_EQ(row.find("hits") != std::string::npos, !s["collisions"].empty()) << row;
  }
  // The stealth verdicts of the paper: Cases 1-3 in C, Cases 4-6 not.
  for (const char* c : {"case1", "case2", "case3"}) {
    const size_t at = report.find(std::string("| ") + c + " | ");
    EXPECT_NE(report.substr(at, report.find('\n', at) - at).find("stealthy: in C"),
              std::string::npos)
        << c;
  }
  for (const char* c : {"case4", "case5", "case6"}) {
    const size_t at = report.find(std::string("| ") + c + " | ");
    EXPECT_EQ(report.substr(at, report.find('\n', at) - at).find("stealthy: in C"),
              std::string::npos)
        << c;
  }
  EXPECT_NE(report.find("![Speed profiles"), std::string::npos);
  EXPECT_NE(report.find("figures/fuel.png"), std::string::npos);
  EXPECT_NE(report.find("acc-attack 0."), std::string::npos);
  EXPECT_NE(report.find("reproduce"), std::string::npos);  // the producing command

  // The mitigation section (issue 22): every case without mitigation and with each action; the
  // row of experiment_mitigate.xml's own action is that run's summary.
  const size_t section = report.find("## Mitigation");
  ASSERT_NE(section, std::string::npos);
  const std::string mitigation = report.substr(section);
  for (const char* c : cases) {
    for (const char* a : {"none", "takeover", "conservative", "fusion", "brake"}) {
      EXPECT_NE(mitigation.find(std::string("| ") + c + " | " + a + " | "), std::string::npos) << c << " " << a;
    }
  }
  const auto run = RunCli("run " + Q(PaperDir() / "experiment_mitigate.xml") + " --attacks " +
                          Q(PaperDir() / "attacks" / "case5.xml") + " --out " + Q(dir / "case5_fusion"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto s = nlohmann::json::parse(ReadText(dir / "case5_fusion" / "summary.json"));
  ASSERT_EQ(s["mitigation"]["action"], "fusion");
  const size_t at = mitigation.find("| case5 | fusion | ");
  const std::string row = mitigation.substr(at, mitigation.find('\n', at) - at);
  EXPECT_NE(row.find("| " + Fixed("%.4f", s["asv_mps"].get<double>()) + " |"), std::string::npos) << row;
  EXPECT_NE(row.find("| none | 50.3 |"), std::string::npos) << row;  // no collision, switched at 50.3 s
  const size_t at_none = mitigation.find("| case5 | none | ");
  EXPECT_NE(mitigation.substr(at_none, mitigation.find('\n', at_none) - at_none).find("v2->v1 @59.6 s"),
            std::string::npos);

  // The safety section (issue 31): every case, case3_ramped and offset_shrink without and with
  // experiment_brake.xml's probe (v1 at 8 m/s^2 from 150 s to 10 m/s); a row is that run's
  // summary. The attack-free string survives the brake; under the gap-shrinking offset, which no
  // detector sees before the brake, v2 hits v1.
  const size_t safety_at = report.find("## Safety");
  ASSERT_NE(safety_at, std::string::npos);
  ASSERT_LT(safety_at, report.find("## Laws"));
  const std::string safety = report.substr(safety_at, report.find("## Laws") - safety_at);
  EXPECT_NE(safety.find("v1 brakes at 8 m/s² from 150 s to 10 m/s"), std::string::npos) << safety;
  for (const char* c : {"baseline", "case1", "case2", "case3", "case4", "case5", "case6",
                        "case3_ramped", "offset_shrink"}) {
    for (const char* p : {"none", "brake"}) {
      EXPECT_NE(safety.find(std::string("| ") + c + " | " + p + " | "), std::string::npos) << c << " " << p;
    }
  }
  const auto safety_row = [&](const std::string& start) {
    const size_t a = safety.find(start);
    return a == std::string::npos ? std::string() : safety.substr(a, safety.find('\n', a) - a);
  };
  for (const char* c : {"baseline", "offset_shrink"}) {
    const auto brake = RunCli("run " + Q(PaperDir() / "experiment_brake.xml") + " --attacks " +
                              Q(PaperDir() / "attacks" / (std::string(c) + ".xml")) + " --out " +
                              Q(dir / (std::string(c) + "_brake")));
    ASSERT_EQ(brake.exit_code, 0) << brake.output;
    const auto sb = nlohmann::json::parse(ReadText(dir / (std::string(c) + "_brake") / "summary.json"));
    const std::string row = safety_row(std::string("| ") + c + " | brake | ");
    const auto& net = sb["safety"]["network"];
    EXPECT_NE(row.find("| " + Fixed("%.3f", net["min_ttc_s"].get<double>()) + " | " +
                       Fixed("%.1f", net["tet_s"].get<double>()) + " | " +
                       Fixed("%.3f", net["max_drac_mps2"].get<double>()) + " |"),
              std::string::npos)
        << row;
    EXPECT_NE(row.find("| none | none | none | none |"), std::string::npos) << row;  // no alarm before 150 s
  }
  // Regression pins (SUMO 1.15, docs/metrics.md#safety-under-an-emergency-brake): no collision
  // and min TTC 4.268 s attack-free; v2 hits v1 9.1 s after the brake starts under the offset.
  EXPECT_NE(safety_row("| baseline | brake | ").find("| baseline | brake | none | 4.268 |"), std::string::npos);
  EXPECT_NE(safety_row("| offset_shrink | brake | ").find("| 1 (v2->v1 @159.1 s) | 0.000 |"), std::string::npos);
  EXPECT_NE(safety_row("| offset_shrink | none | ").find("| offset_shrink | none | none |"), std::string::npos);

  // The per-law section (issue 23): every case under each law; a row is that law's run.
  const size_t laws_at = report.find("## Laws");
  ASSERT_NE(laws_at, std::string::npos);
  const std::string laws = report.substr(laws_at);  // the last section
  for (const char* law : {"OVRV (ovrv)", "ACC (acc)", "CACC (cacc)", "linear (linear)",
                          "IDM (idm)", "expression (fvdm)"}) {
    for (const char* c : cases) {
      EXPECT_NE(laws.find(std::string("| ") + law + " | " + c + " | "), std::string::npos) << law << c;
    }
  }
  const auto acc = RunCli("run " + Q(PaperDir() / "experiment_law_acc.xml") + " --attacks " +
                          Q(PaperDir() / "attacks" / "case2.xml") + " --out " + Q(dir / "acc_case2"));
  ASSERT_EQ(acc.exit_code, 0) << acc.output;
  const auto sa = nlohmann::json::parse(ReadText(dir / "acc_case2" / "summary.json"));
  const size_t acc_at = laws.find("| ACC (acc) | case2 | ");
  const std::string acc_row = laws.substr(acc_at, laws.find('\n', acc_at) - acc_at);
  EXPECT_NE(acc_row.find("| " + Fixed("%.4f", sa["asv_mps"].get<double>()) + " |"), std::string::npos)
      << acc_row;
  // check under SUMO's ACC: Case 2 in C; at equilibrium the perceived spacing
  // 0.5 s + 0.4 sin(s) is the nominal 28.5 m, at s = 56.80 m.
  EXPECT_NE(acc_row.find("| in C | 56.80 | no |"), std::string::npos) << acc_row;
}

// Issue 28 item 19: report.md described a V2V attack as "g1 = none, g2 = none"; it names the
// function it has. A platoon scenario cut to 50 s (baseline + the shipped v2v.xml).
TEST(Reproduce, ReportDescribesAV2vAttackByItsOwnFunction) {
  TempDir dir("reproduce-v2v");
  const auto platoon = testing::SourceDir() / "scenarios" / "platoon";
  std::filesystem::create_directories(dir / "scenario" / "attacks");
  std::string exp = ReadText(platoon / "experiment.xml");
  const std::string cfg = "config=\"platoon.sumocfg\"";
  exp.replace(exp.find(cfg), cfg.size(), "config=\"" + (platoon / "platoon.sumocfg").string() + "\"");
  const std::string end = "end=\"150\"";
  exp.replace(exp.find(end), end.size(), "end=\"50\"");
  const std::string asv_end = "asvEnd=\"150\"";
  exp.replace(exp.find(asv_end), asv_end.size(), "asvEnd=\"50\"");
  testing::WriteText(dir / "scenario" / "experiment.xml", exp);
  for (const char* name : {"baseline.xml", "v2v.xml"}) {
    std::filesystem::copy_file(platoon / "attacks" / name, dir / "scenario" / "attacks" / name);
  }
  const auto r = RunCli("reproduce " + Q(dir / "scenario") + " --out " + Q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = ReadText(dir / "out" / "report.md");
  EXPECT_NE(report.find("additive leaderSpeed = 2 on [40, 100) s"), std::string::npos) << report;
  EXPECT_EQ(report.find("g1 = none"), std::string::npos) << report;
}

TEST(Plot, AnyRunsGetTheSameFigures) {
  TempDir dir("plot");
  for (const char* c : {"baseline", "case2"}) {
    const auto r = RunCli("run " + Q(PaperDir() / "experiment.xml") + " --attacks " +
                          Q(PaperDir() / "attacks" / (std::string(c) + ".xml")) + " --out " +
                          Q(dir / c));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto r = RunCli("plot " + Q(dir / "baseline") + " " + Q(dir / "case2") + " --out " +
                        Q(dir / "fig"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"speed_baseline", "speed_case2", "displacement_case2", "asv", "fuel"}) {
    ExpectFigure(dir / "fig" / f);
  }
  // Only one attacked run: no panel.
  EXPECT_FALSE(std::filesystem::exists(dir / "fig" / "speed_panel.png"));
}

TEST(Plot, WithoutGnuplotSaysWhatToInstall) {
  TempDir dir("plot");
  const auto run = RunCli("run " + Q(PaperDir() / "experiment.xml") + " --out " + Q(dir / "b"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // An empty PATH hides gnuplot; the binary is called by absolute path.
  const std::string cmd = "env PATH=/nonexistent '" + std::string(ACC_ATTACK_BINARY) + "' plot " +
                          Q(dir / "b") + " --out " + Q(dir / "fig") + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_NE(out.find("apt-get install gnuplot-nox"), std::string::npos) << out;
}

TEST(Plot, RejectsFoldersThatAreNotRuns) {
  TempDir dir("plot");
  std::filesystem::create_directories(dir / "empty");
  const auto r = RunCli("plot " + Q(dir / "empty"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no summary.json"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace accattack
