// Issue 23 through the run pipeline (sensor -> attack -> law -> actuator -> engine): SUMO's own
// carFollowModel="ACC"/"CACC" against acc-attack's ACC/CACC controllers, the per-law paper
// experiments, and the CACC platoon with V2V and radar attacks on every engine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/side_by_side_routes.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;
using testing::Q;
using testing::ReadCsv;
using testing::ReadText;
using testing::RunCli;
using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;

// Issue 23's profile of the leaders: 25 -> 15 -> 25 m/s at 1 m/s^2.
const char* kMildProfile = "25 - min(max(t - 20, 0), 10) + min(max(t - 50, 0), 10)";

// Two strings of a leader and 3 followers on the paper's road, 3 km apart: string a is driven
// by SUMO's `sumo_model`, string b by acc-attack's controller of the same law. Both leaders
// drive `profile` (by default issue 23's) as <profile>s. docs/laws.md, "Side by side".
void WriteSideBySide(const std::filesystem::path& dir, const std::string& sumo_model,
                     const std::string& controller, const std::string& profile = kMildProfile,
                     const testing::SideBySideOptions& routes = testing::SideBySideOptions{}) {
  WriteText(dir / "r.rou.xml", testing::SideBySideRoutes(sumo_model, routes));
  WriteText(dir / "s.sumocfg",
            "<configuration><input><net-file value=\"" + (PaperDir() / "paper.net.xml").string() +
                "\"/><route-files value=\"r.rou.xml\"/></input></configuration>\n");
  WriteText(dir / "e.xml",
            "<experiment>\n  <sumo config=\"s.sumocfg\" step-length=\"0.1\" end=\"120\"/>\n  " +
                controller +
                "\n  <acc vehicles=\"b1 b2 b3\" controller=\"c\"/>\n"
                "  <profile vehicles=\"a0 b0\" beacons=\"true\" speed=\"" + profile + "\"/>\n"
                "</experiment>\n");
}

// max over samples and followers of |v(a_i) - v(b_i)| [m/s], and the lowest speed of a1.
std::pair<double, double> CompareStrings(const std::filesystem::path& dir) {
  const auto run = RunCli("run " + Q(dir / "e.xml") + " --no-progress --out " + Q(dir / "out"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  const auto t = ReadCsv(dir / "out" / "trajectories.csv");
  const size_t ct = t.Column("time"), cv = t.Column("vehicle"), cs = t.Column("speed_mps");
  std::map<std::pair<std::string, std::string>, double> speed;  // (time, vehicle)
  for (const auto& row : t.rows) speed[{row[ct], row[cv]}] = std::stod(row[cs]);
  double worst = 0.0, lowest = 1e9;
  size_t compared = 0;
  for (const auto& [key, v] : speed) {
    if (key.second[0] != 'a' || key.second == "a0") continue;
    const auto other = speed.find({key.first, "b" + key.second.substr(1)});
    if (other == speed.end()) continue;
    worst = std::max(worst, std::fabs(v - other->second));
    if (key.second == "a1") lowest = std::min(lowest, v);
    ++compared;
  }
  EXPECT_EQ(compared, 3u * 1201u) << "every follower at every sample";
  return {worst, lowest};
}

std::filesystem::path PlatoonDir() { return SourceDir() / "scenarios" / "platoon"; }

const char* kAcc =
    "<controller id=\"c\" model=\"ACC\" tau=\"1\" minGap=\"2.5\" length=\"5\" accelMax=\"3\" "
    "decelMax=\"9\" speedMax=\"30\" sensorRange=\"1000\"";

TEST(Laws, AccControllerDrivesLikeSumosOwnAcc) {
  TempDir dir("laws-acc");
  WriteSideBySide(dir.path(), "ACC", std::string(kAcc) + "/>");
  const auto [worst, lowest] = CompareStrings(dir.path());
  std::printf("ACC: max |v_sumo - v_acc-attack| = %.3g m/s, a1 down to %.2f m/s\n", worst, lowest);
  EXPECT_LT(lowest, 16.0) << "the follower has to brake with the leader";
  EXPECT_LT(worst, 1e-6);  // the issue asks 0.2 m/s; it is SUMO's own formula
}

// Negative control: SUMO >= 1.19's margin (no vehicle length, PR #13755) is not 1.15's.
TEST(Laws, AccControllerWithoutTheLengthInItsMarginDoesNotAgree) {
  TempDir dir("laws-acc-l0");
  std::string c = kAcc;
  c.replace(c.find("length=\"5\""), 10, "length=\"0\"");
  WriteSideBySide(dir.path(), "ACC", c + "/>");
  EXPECT_GT(CompareStrings(dir.path()).first, 0.2);
}

const char* kCacc =
    "<controller id=\"c\" model=\"CACC\" tau=\"1\" minGap=\"2.5\" length=\"5\" accelMax=\"3\" "
    "decelMax=\"9\" speedMax=\"30\" sensorRange=\"1000\"";

TEST(Laws, CaccControllerDrivesLikeSumosOwnCacc) {
  TempDir dir("laws-cacc");
  WriteSideBySide(dir.path(), "CACC", std::string(kCacc) + "/>");
  const auto [worst, lowest] = CompareStrings(dir.path());
  std::printf("CACC: max |v_sumo - v_acc-attack| = %.3g m/s, a1 down to %.2f m/s\n", worst, lowest);
  EXPECT_LT(lowest, 16.0);
  EXPECT_LT(worst, 1e-6);
}

// Negative controls: the paper's sign of h a in the gap-error derivative (issue #15683), and
// a beacon 0.3 s late, are not SUMO 1.15's CACC.
TEST(Laws, CaccControllerWithThePapersSignOrALateBeaconDoesNotAgree) {
  TempDir dir("laws-cacc-sign");
  WriteSideBySide(dir.path(), "CACC", std::string(kCacc) + " ownAccelSign=\"-1\"/>");
  EXPECT_GT(CompareStrings(dir.path()).first, 0.2);
  TempDir late("laws-cacc-late");
  WriteSideBySide(late.path(), "CACC", std::string(kCacc) + " beaconLatency=\"0.3\"/>");
  EXPECT_GT(CompareStrings(late.path()).first, 0.05);
}


nlohmann::json Summary(const std::filesystem::path& run) {
  return nlohmann::json::parse(ReadText(run / "summary.json"));
}

// Issue 28 item 13: the profiles on which SUMO's followSpeed override binds. (a) the leader's
// speed steps 25 -> 21 -> 15 -> 21 m/s, the followers inserted 12.5 m beyond CACC's
// equilibrium; (b) hard braking at 8 m/s^2 to 3 m/s; (c) insertion 100 m behind a 20 m/s
// leader at 25 m/s; (d) tau 1.6 s, minGap 2 m, length 4 m from CACC's equilibrium (2 + 1.6 * 25
// = 42 m spacing) on (a)'s steps. (On the mild profile that vType needs no override: the law
// alone agrees to 4e-12 m/s once both strings depart at t = 0, docs/laws.md.)
struct Item13Variant {
  const char* name;
  std::string profile;
  testing::SideBySideOptions routes;
};

std::vector<Item13Variant> Item13Variants() {
  testing::SideBySideOptions far;
  far.first_gap_m = far.gap_m = 100.0;
  far.leader_speed = 20.0;
  far.no_insertion_checks = true;  // SUMO's ACC string would depart 1.4 s late
  testing::SideBySideOptions vtype;
  vtype.tau = 1.6;
  vtype.min_gap = 2.0;
  vtype.length = 4.0;
  vtype.first_gap_m = vtype.gap_m = 46.0;
  vtype.no_insertion_checks = true;  // SUMO would insert one vehicle per step
  const std::string steps = "25 - 4*(t >= 20) - 6*(t >= 40) + 6*(t >= 60)";
  return {{"steps", steps, {}},
          {"brake8", "min(max(3, 25 - 8*max(t - 10, 0)) + 2*max(t - 30, 0), 25)", {}},
          {"far", "20", far},
          {"vtype", steps, vtype}};
}

// The side-by-side controller of `model` for the variant's vType, plus `extra` attributes.
std::string Item13Controller(const char* model, const testing::SideBySideOptions& o,
                             const std::string& extra) {
  return "<controller id=\"c\" model=\"" + std::string(model) + "\" tau=\"" +
         std::to_string(o.tau) + "\" minGap=\"" + std::to_string(o.min_gap) + "\" length=\"" +
         std::to_string(o.length) +
         "\" accelMax=\"3\" decelMax=\"9\" speedMax=\"30\" sensorRange=\"1000\" " + extra + "/>";
}

// Runs one variant; returns the largest speed difference and the run's summary.
std::pair<double, nlohmann::json> RunItem13(const Item13Variant& v, const char* model,
                                            const std::string& extra) {
  TempDir dir(std::string("laws-item13-") + v.name);
  WriteSideBySide(dir.path(), model, Item13Controller(model, v.routes, extra), v.profile,
                  v.routes);
  const double worst = CompareStrings(dir.path()).first;
  return {worst, Summary(dir.path() / "out")};
}

long FleetCount(const nlohmann::json& summary, const char* key) {
  long n = 0;
  for (const auto& [id, st] : summary["acc_vehicles"].items()) n += st[key].get<long>();
  return n;
}

// With sumoSemantics="true" the CACC controller is SUMO's own CACC on every variant, where
// the override binds; without it (the negative control) it is not.
TEST(Laws, CaccWithSumoSemanticsDrivesLikeSumosOwnCaccWhereTheOverrideBinds) {
  for (const Item13Variant& v : Item13Variants()) {
    const auto [worst, summary] = RunItem13(v, "CACC", "sumoSemantics=\"true\"");
    const long capped = FleetCount(summary, "safe_speed_capped_steps");
    std::printf("CACC %s, sumoSemantics: max |v_sumo - v_acc-attack| = %.3g m/s, override bound "
                "on %ld steps\n", v.name, worst, capped);
    EXPECT_LT(worst, 0.05) << v.name;
    EXPECT_GT(capped, 0) << v.name << ": the variant has to make the override bind";
    EXPECT_EQ(FleetCount(summary, "beyond_emergency_decel_steps"), 0) << v.name;
    const double off = RunItem13(v, "CACC", "").first;
    std::printf("CACC %s, the law alone: max |v_sumo - v_acc-attack| = %.3g m/s\n", v.name, off);
    EXPECT_GT(off, 0.2) << v.name;
  }
}

TEST(Laws, AccWithSumoSemanticsDrivesLikeSumosOwnAccOnTheSameVariants) {
  for (const Item13Variant& v : Item13Variants()) {
    const auto [worst, summary] = RunItem13(v, "ACC", "sumoSemantics=\"true\"");
    std::printf("ACC %s, sumoSemantics: max |v_sumo - v_acc-attack| = %.3g m/s, override bound "
                "on %ld steps\n", v.name, worst, FleetCount(summary, "safe_speed_capped_steps"));
    EXPECT_LT(worst, 0.05) << v.name;
    EXPECT_EQ(FleetCount(summary, "beyond_emergency_decel_steps"), 0) << v.name;
  }
}

// Issue 28 item 13: the paper string with v2-v5 under the shipped CACC controller and v1
// stepping 25 -> 21 -> 15 -> 21 m/s. supervisor="sumo" lets SUMO's safe speed of the vType
// brake far beyond the vType's emergencyDecel (2.5 m/s^2): refused by default, counted with
// beyondEmergencyDecel="count"; with sumoSemantics no step brakes beyond it.
void WritePaperSteps(const std::filesystem::path& dir, const std::string& attrs) {
  WriteText(dir / "e.xml",
            "<experiment>\n  <sumo config=\"" + (PaperDir() / "paper.sumocfg").string() +
                "\" step-length=\"0.1\" end=\"100\"/>\n"
                "  <controller id=\"cacc\" model=\"CACC\" tau=\"1.0\" minGap=\"2.5\" "
                "length=\"5\" tauCACCToACC=\"1.0\" accelMax=\"1.4\" decelMax=\"2.5\" "
                "speedMax=\"30\" sensorRange=\"1000\" " + attrs + "/>\n"
                "  <acc vehicles=\"v2 v3 v4 v5\" controller=\"cacc\"/>\n"
                "  <profile vehicles=\"v1\" beacons=\"true\" "
                "speed=\"25 - 4*(t >= 20) - 6*(t >= 40) + 6*(t >= 60)\"/>\n"
                "  <output trajectories=\"acc\" period=\"0.1\"/>\n"
                "</experiment>\n");
}

double LowestAccel(const std::filesystem::path& run) {
  const auto t = ReadCsv(run / "trajectories.csv");
  const size_t ca = t.Column("accel_mps2");
  double lowest = 0.0;
  for (const auto& row : t.rows) lowest = std::min(lowest, std::stod(row[ca]));
  return lowest;
}

TEST(Laws, NoVehicleOfOursBrakesBeyondItsEmergencyDecel) {
  TempDir dir("laws-emergency");
  WritePaperSteps(dir.path(), "supervisor=\"sumo\"");
  const auto refused = RunCli("run " + Q(dir / "e.xml") + " --no-progress --out " + Q(dir / "a"));
  EXPECT_NE(refused.exit_code, 0) << refused.output;
  EXPECT_NE(refused.output.find("beyond its vType's emergencyDecel 2.5"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("supervisor=\"sumo\""), std::string::npos) << refused.output;

  WritePaperSteps(dir.path(), "supervisor=\"sumo\" beyondEmergencyDecel=\"count\"");
  const auto counted = RunCli("run " + Q(dir / "e.xml") + " --no-progress --out " + Q(dir / "b"));
  ASSERT_EQ(counted.exit_code, 0) << counted.output;
  const auto summary = Summary(dir / "b");
  EXPECT_GT(FleetCount(summary, "beyond_emergency_decel_steps"), 0);
  EXPECT_LT(LowestAccel(dir / "b"), -2.5 - 1.0) << "the violation the count stands for";

  for (const std::string attrs : {"", "sumoSemantics=\"true\""}) {
    WritePaperSteps(dir.path(), attrs);
    const auto ok = RunCli("run " + Q(dir / "e.xml") + " --no-progress --out " + Q(dir / "c"));
    ASSERT_EQ(ok.exit_code, 0) << attrs << ok.output;
    EXPECT_EQ(FleetCount(Summary(dir / "c"), "beyond_emergency_decel_steps"), 0) << attrs;
    EXPECT_GE(LowestAccel(dir / "c"), -2.5 - 1e-3) << attrs;
    std::filesystem::remove_all(dir / "c");
  }
}

// The emergency floor between samples: the paper experiment with decelMax="9" (above the paper
// vType's emergencyDecel 2.5) under Case 4, whose v2 brakes as hard as it may at the attack's
// onset. SUMO and the ODE engine's euler hold it at -2.5 m/s^2 at every step. Before, rk4 and
// dopri5 evaluated the law at their stages without the floor, realised -2.51 m/s^2 over the
// step to 50.9 s and stopped the run (exit 3) with a physics violation blamed on "SUMO".
TEST(Laws, IntegratorStagesBrakeNoHarderThanTheEmergencyDecel) {
  TempDir dir("laws-emergency-stages");
  std::string text = ReadText(PaperDir() / "experiment.xml");
  text.replace(text.find("decelMax=\"2.5\""), 14, "decelMax=\"9\"");
  text.replace(text.find("\"paper.sumocfg\""), 15,
               "\"" + (PaperDir() / "paper.sumocfg").string() + "\"");
  text.replace(text.find("\"attacks/baseline.xml\""), 22,
               "\"" + (PaperDir() / "attacks" / "baseline.xml").string() + "\"");
  WriteText(dir / "e.xml", text);
  const std::string attack = " --attacks " + Q(PaperDir() / "attacks" / "case4.xml");
  const auto sumo = RunCli("run " + Q(dir / "e.xml") + attack + " --out " + Q(dir / "sumo"));
  ASSERT_EQ(sumo.exit_code, 0) << sumo.output;
  EXPECT_NEAR(LowestAccel(dir / "sumo"), -2.5, 1e-9) << "the floor binds on SUMO";
  const double asv = Summary(dir / "sumo")["asv_mps"].get<double>();
  for (const char* integrator : {"rk4", "dopri5"}) {
    const auto r = RunCli("run " + Q(dir / "e.xml") + attack + " --engine ode --integrator " +
                          integrator + " --out " + Q(dir / integrator));
    ASSERT_EQ(r.exit_code, 0) << integrator << ": " << r.output;
    EXPECT_GE(LowestAccel(dir / integrator), -2.5 - 1e-9) << integrator;
    // The integrators differ from SUMO's update by O(dt): 8.8535 against 8.8478 m/s.
    EXPECT_NEAR(Summary(dir / integrator)["asv_mps"].get<double>(), asv, 0.05) << integrator;
  }
}

// Runs `experiment` (with `attacks` unless empty) on each engine ("sumo" first; an engine may
// carry options, e.g. "ode --integrator euler") into <out_prefix><engine's first word>, and
// expects every trajectories.csv to equal embedded SUMO's, which it returns through `sumo`.
void RunOnEveryEngine(const std::filesystem::path& experiment, const std::filesystem::path& attacks,
                      const std::string& out_prefix, std::string& sumo,
                      const std::vector<std::string>& engines = {"sumo", "traci", "ode"}) {
  for (const std::string& e : engines) {
    const std::filesystem::path out = out_prefix + e.substr(0, e.find(' '));
    const auto run = RunCli("run " + Q(experiment) + (attacks.empty() ? "" : " --attacks " + Q(attacks)) +
                            " --engine " + e + " --no-progress --out " + Q(out));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string traj = ReadText(out / "trajectories.csv");
    if (e == "sumo") {
      sumo = traj;
    } else {
      EXPECT_EQ(traj, sumo) << experiment << " on " << e;
    }
  }
}

// The same V2V and radar attacks give byte-identical trajectories on embedded SUMO, over TraCI
// and on the ODE engine (Euler at SUMO's step), and each attack changes the platoon.
TEST(Laws, PlatoonUnderV2vAndRadarAttacksIsEqualOnEveryEngine) {
  TempDir dir("platoon");
  std::map<std::string, std::string> embedded;
  for (const std::string c : {"baseline", "v2v", "radar"}) {
    ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment.xml", PlatoonDir() / "attacks" / (c + ".xml"),
                                             (dir / (c + "-")).string(), embedded[c]));
    EXPECT_EQ(Summary(dir / (c + "-sumo"))["collisions"].size(), 0u) << c;
  }
  EXPECT_NE(embedded["v2v"], embedded["baseline"]);
  EXPECT_NE(embedded["radar"], embedded["baseline"]);
}

// speed and position of every sample, in file order.
std::vector<std::string> Motion(const std::filesystem::path& run) {
  const auto t = ReadCsv(run / "trajectories.csv");
  const size_t cs = t.Column("speed_mps"), cp = t.Column("pos_m");
  std::vector<std::string> out;
  for (const auto& row : t.rows) out.push_back(row[cs] + " " + row[cp]);
  return out;
}

// p4's spacing [m] by sample time (x 10, rounded) over [from, to] s.
std::map<long, double> SpacingOfP4(const std::filesystem::path& run, double from, double to) {
  const auto t = ReadCsv(run / "trajectories.csv");
  std::map<long, double> out;
  for (const auto& row : t.rows) {
    const double time = std::stod(row[t.Column("time")]);
    if (row[t.Column("vehicle")] == "p4" && time >= from - 1e-9 && time <= to + 1e-9) {
      out[std::lround(time * 10.0)] = std::stod(row[t.Column("spacing_m")]);
    }
  }
  return out;
}

// A researcher's own CACC (an expression reading the beacon's acceleration) under an attack on
// that acceleration: equal on every engine, and p4 closes in by ka 1.5 / ks = 6 m against the
// same law's attack-free run (the law is linear, so the difference is the step response to the
// falsified 1.5 m/s^2: -ka 1.5 / ks at steady state). SUMO's CACC does not read it: the same
// attack leaves every speed and position as they were.
TEST(Laws, BeaconAccelerationAttackMovesOnlyALawThatReadsIt) {
  TempDir dir("platoon-accel");
  std::string embedded;
  ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment_expression.xml",
                                           PlatoonDir() / "attacks" / "v2v_accel.xml", (dir / "").string(), embedded));
  const auto base_run = RunCli("run " + Q(PlatoonDir() / "experiment_expression.xml") + " --attacks " +
                               Q(PlatoonDir() / "attacks" / "baseline.xml") + " --no-progress --out " +
                               Q(dir / "expression-baseline"));
  ASSERT_EQ(base_run.exit_code, 0) << base_run.output;
  const double ka = 0.8, ks = 0.2, falsified = 1.5;  // experiment_expression.xml, v2v_accel.xml
  const auto attacked = SpacingOfP4(dir / "sumo", 40.0, 100.0);
  const auto baseline = SpacingOfP4(dir / "expression-baseline", 40.0, 100.0);
  ASSERT_EQ(attacked.size(), 601u);
  ASSERT_EQ(baseline.size(), 601u);
  double closest = 1e9, closest_baseline = 1e9;
  for (const auto& [k, s] : attacked) closest = std::min(closest, s);
  for (const auto& [k, s] : baseline) closest_baseline = std::min(closest_baseline, s);
  EXPECT_NEAR(closest, closest_baseline - ka * falsified / ks, 0.05);
  // Steady state at the end of the attack (60 s after its start): the whole difference.
  EXPECT_NEAR(attacked.at(999) - baseline.at(999), -ka * falsified / ks, 0.01);
  for (const std::string c : {"baseline", "v2v_accel"}) {
    const auto run = RunCli("run " + Q(PlatoonDir() / "experiment.xml") + " --attacks " +
                            Q(PlatoonDir() / "attacks" / (c + ".xml")) + " --no-progress --out " +
                            Q(dir / ("cacc-" + c)));
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  EXPECT_EQ(Motion(dir / "cacc-v2v_accel"), Motion(dir / "cacc-baseline"));
}

// Plexe's Ploeg (issue 32) through the run pipeline on the platoon: equal on every engine; it
// reads the beacon's acceleration only, so a falsified beacon speed (attacks/v2v.xml) leaves
// every speed and position as they were, and a falsified acceleration (+1.5 m/s^2 on p4,
// attacks/v2v_accel.xml) closes p4 in by 1.5 / kp = 7.5 m at steady state (u' = 0, a = 0,
// dv = 0: kp de + 1.5 = 0), 20 s after the leader's last change (the spacing error's
// dynamics s^2 + kd s + kp decays at 0.35 /s).
TEST(Laws, PloegPlatoonIsEqualOnEveryEngineAndReadsOnlyTheBeaconsAcceleration) {
  TempDir dir("platoon-ploeg");
  std::map<std::string, std::string> embedded;
  for (const std::string c : {"baseline", "v2v", "v2v_accel"}) {
    ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment_ploeg.xml",
                                             PlatoonDir() / "attacks" / (c + ".xml"), (dir / (c + "-")).string(),
                                             embedded[c]));
    EXPECT_EQ(Summary(dir / (c + "-sumo"))["collisions"].size(), 0u) << c;
  }
  EXPECT_EQ(Motion(dir / "v2v-sumo"), Motion(dir / "baseline-sumo"));
  const auto attacked = SpacingOfP4(dir / "v2v_accel-sumo", 40.0, 100.0);
  const auto baseline = SpacingOfP4(dir / "baseline-sumo", 40.0, 100.0);
  ASSERT_EQ(attacked.size(), 601u);
  ASSERT_EQ(baseline.size(), 601u);
  // Ploeg's equilibrium at 25 m/s: minGap 2.5 + 2 + 0.5 * 25 = 17 m.
  EXPECT_NEAR(baseline.at(999), 17.0, 0.01);
  EXPECT_NEAR(attacked.at(999) - baseline.at(999), -1.5 / 0.2, 0.01);
}

// PATH's CACC (issue 32) through the run pipeline on the platoon: equal on every engine, no
// collision, every follower at PATH's constant spacing minGap + 5 = 7.5 m after the leader's
// last change (the spacing error's dynamics s^2 + 0.4 s + 0.04: a double root at -0.2 /s, so
// 1e-3 of the 13 m start is left after 50 s). It reads its platoon leader's (p0's) beacons:
// with p0 sending none, p1 has neither beacon and falls back to Plexe's ACC, minGap + 2 +
// 1.5 v = 42 m at 25 m/s, and p1 (the first beacon sender) heads p2-p7's platoon: they keep
// PATH's 7.5 m.
TEST(Laws, PathPlatoonIsEqualOnEveryEngineAndFallsBackWithoutThePlatoonLeader) {
  TempDir dir("platoon-path");
  std::string embedded;
  ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment_path.xml", {}, (dir / "").string(), embedded));
  EXPECT_EQ(Summary(dir / "sumo")["collisions"].size(), 0u);
  const auto spacing = SpacingOfP4(dir / "sumo", 100.0, 150.0);
  ASSERT_EQ(spacing.size(), 501u);
  EXPECT_NEAR(spacing.rbegin()->second, 7.5, 0.01);
  std::string xml = ReadText(PlatoonDir() / "experiment_path.xml");
  xml.replace(xml.find("beacons=\"true\""), 15, "beacons=\"false\"");
  xml.replace(xml.find("platoon.sumocfg"), 15, (PlatoonDir() / "platoon.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (PlatoonDir() / "attacks/baseline.xml").string());
  WriteText(dir / "silent.xml", xml);
  const auto run = RunCli("run " + Q(dir / "silent.xml") + " --no-progress --out " + Q(dir / "silent"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Summary(dir / "silent")["collisions"].size(), 0u);
  const auto t = ReadCsv(dir / "silent" / "trajectories.csv");
  std::map<std::string, double> last;  // each follower's spacing at the end
  for (const auto& row : t.rows) {
    if (row[t.Column("vehicle")] != "p0") last[row[t.Column("vehicle")]] = std::stod(row[t.Column("spacing_m")]);
  }
  EXPECT_NEAR(last.at("p1"), 2.5 + 2.0 + 1.5 * 25.0, 0.5);
  for (const char* v : {"p2", "p3", "p4", "p5", "p6", "p7"}) EXPECT_NEAR(last.at(v), 7.5, 0.01) << v;
}

// Plexe's Consensus (issue 32) through the run pipeline on the platoon: equal on every engine,
// no collision, every follower at the law's spacing 15 + 0.8 v = 35 m at 25 m/s after the
// leader's last change (they start at 20.5 m and open up). It reads its predecessor's beacon:
// with p0 sending none, p1 falls back to Plexe's ACC (minGap + 2 + 1.5 v = 42 m at 25 m/s)
// while p2-p7 hear their beacon-sending predecessors and keep 35 m.
TEST(Laws, ConsensusPlatoonIsEqualOnEveryEngineAndFallsBackWithoutBeacons) {
  TempDir dir("platoon-consensus");
  std::string embedded;
  ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment_consensus.xml", {}, (dir / "").string(), embedded));
  EXPECT_EQ(Summary(dir / "sumo")["collisions"].size(), 0u);
  const auto spacing = SpacingOfP4(dir / "sumo", 100.0, 150.0);
  ASSERT_EQ(spacing.size(), 501u);
  EXPECT_NEAR(spacing.rbegin()->second, 15.0 + 0.8 * 25.0, 0.01);
  std::string xml = ReadText(PlatoonDir() / "experiment_consensus.xml");
  xml.replace(xml.find("beacons=\"true\""), 15, "beacons=\"false\"");
  xml.replace(xml.find("platoon.sumocfg"), 15, (PlatoonDir() / "platoon.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (PlatoonDir() / "attacks/baseline.xml").string());
  WriteText(dir / "silent.xml", xml);
  const auto run = RunCli("run " + Q(dir / "silent.xml") + " --no-progress --out " + Q(dir / "silent"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Summary(dir / "silent")["collisions"].size(), 0u);
  const auto t = ReadCsv(dir / "silent" / "trajectories.csv");
  std::map<std::string, double> last;  // each follower's spacing at the end
  for (const auto& row : t.rows) {
    if (row[t.Column("vehicle")] != "p0") last[row[t.Column("vehicle")]] = std::stod(row[t.Column("spacing_m")]);
  }
  EXPECT_NEAR(last.at("p1"), 2.5 + 2.0 + 1.5 * 25.0, 0.5);
  for (const char* v : {"p2", "p3", "p4", "p5", "p6", "p7"}) EXPECT_NEAR(last.at(v), 35.0, 0.01) << v;
}

// Flatbed (issue 32) behind actuatorLag 0.5 s through the run pipeline on the platoon: equal on
// embedded SUMO, TraCI and the ODE engine's euler, no collision, every follower at the
// constant spacing minGap + 5 = 7.5 m at the end; without the lag the controller is unstable
// at 0.1 s steps (u_k = -2.4 a_{k-1} + ...): p4 drives a limit cycle between its actuator's
// bounds (3 and -9 m/s^2 in 1317 of its 1501 steps on this machine) and never settles. An integrating engine
// (rk4) cannot apply a per-step lag: refused, naming the controller.
TEST(Laws, FlatbedPlatoonWithActuatorLagIsEqualOnEveryEngine) {
  TempDir dir("platoon-flatbed");
  std::string embedded;
  ASSERT_NO_FATAL_FAILURE(RunOnEveryEngine(PlatoonDir() / "experiment_flatbed.xml", {}, (dir / "").string(), embedded,
                                           {"sumo", "traci", "ode --integrator euler"}));
  EXPECT_EQ(Summary(dir / "sumo")["collisions"].size(), 0u);
  const auto spacing = SpacingOfP4(dir / "sumo", 100.0, 150.0);
  ASSERT_EQ(spacing.size(), 501u);
  EXPECT_NEAR(spacing.rbegin()->second, 7.5, 0.01);
  std::string xml = ReadText(PlatoonDir() / "experiment_flatbed.xml");
  xml.replace(xml.find("platoon.sumocfg"), 15, (PlatoonDir() / "platoon.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (PlatoonDir() / "attacks/baseline.xml").string());
  WriteText(dir / "lagged.xml", xml);
  xml.replace(xml.find(" actuatorLag=\"0.5\""), 18, "");
  WriteText(dir / "unlagged.xml", xml);
  auto run = RunCli("run " + Q(dir / "unlagged.xml") + " --no-progress --out " + Q(dir / "unlagged"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto t = ReadCsv(dir / "unlagged" / "trajectories.csv");
  long saturated = 0;
  for (const auto& row : t.rows) {
    const double a = std::stod(row[t.Column("accel_mps2")]);
    if (row[t.Column("vehicle")] == "p4" && (std::abs(a - 3.0) < 1e-6 || std::abs(a + 9.0) < 1e-6)) {
      ++saturated;
    }
  }
  EXPECT_GT(saturated, 1000);
  EXPECT_GT(std::abs(SpacingOfP4(dir / "unlagged", 149.9, 149.9).begin()->second - 7.5), 1.0);
  run = RunCli("run " + Q(dir / "lagged.xml") + " --engine ode --integrator rk4 --no-progress --out " +
               Q(dir / "rk4"));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("controller 'flatbed' has actuatorLag=\"0.5\""), std::string::npos)
      << run.output;
}

// `check` under each law: the paper's verdicts with witnesses, and V2V attacks judged on g3.
TEST(Laws, CheckJudgesEveryLawAndTheBeacon) {
  for (const std::string law : {"acc", "cacc", "linear", "idm", "expression"}) {
    const auto r = RunCli("check " + Q(PaperDir() / "attacks" / "case5.xml") + " --experiment " +
                          Q(PaperDir() / ("experiment_law_" + law + ".xml")) + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    const auto& a = j["attacks"][0];
    EXPECT_FALSE(a["stealthy"].get<bool>()) << law;
    ASSERT_FALSE(a["violations"].empty()) << law;
    EXPECT_EQ(a["violations"][0]["function"], "g1") << law;
    EXPECT_NEAR(a["violations"][0]["derivative"].get<double>(), 10.0, 1e-6) << law;
  }
  TempDir dir("laws-check");
  WriteText(dir / "a.xml",
            "<attacks>\n  <attack id=\"fast\" type=\"additive\" leaderSpeed=\"0.5*vl\" "
            "vehicles=\"p4\" begin=\"40\" end=\"100\"/>\n</attacks>\n");
  auto r = RunCli("check " + Q(dir / "a.xml") + " --experiment " + Q(PlatoonDir() / "experiment.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("collision-prone: g3' = 0.5 > 0 at every vl"), std::string::npos) << r.output;
  r = RunCli("check " + Q(PlatoonDir() / "attacks" / "v2v.xml") + " --experiment " +
             Q(PlatoonDir() / "experiment.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("in C (g1 absent, g2 absent, g3' in [0, 0])"), std::string::npos) << r.output;
  // The falsified beacon's equilibrium: e = -0.05 * 2 / 0.45 m in collision avoidance.
  EXPECT_NE(r.output.find("s_eq = 17.28 m (nominal 17.5 m)"), std::string::npos) << r.output;
}

// With the detectors: the falsified beacon reaches the cross-check (which alarms on p4 within
// 0.2 s), the falsified radar the consistency detector.
TEST(Laws, PlatoonDetectorsSeeEachChannel) {
  TempDir dir("platoon-detect");
  for (const std::string c : {"v2v", "radar"}) {
    const auto run = RunCli("run " + Q(PlatoonDir() / "experiment_detect.xml") + " --attacks " +
                            Q(PlatoonDir() / "attacks" / (c + ".xml")) +
                            " --trajectories none --no-progress --out " + Q(dir / c));
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  const auto v2v = Summary(dir / "v2v")["detection"];
  EXPECT_EQ(v2v["crosscheck"]["false_alarms"], 0);
  EXPECT_NEAR(v2v["crosscheck"]["first_alarm_s"].get<double>(), 40.1, 0.11);
  const auto radar = Summary(dir / "radar")["detection"];
  EXPECT_EQ(radar["crosscheck"]["alarms"], 0) << "the beacon is honest";
  EXPECT_NEAR(radar["consistency"]["first_alarm_s"].get<double>(), 40.0, 0.11);
}

// The paper's experiment with each law as vehicle 2's: each runs, Case 5 still collides, and
// the laws give different numbers (the table in docs/laws.md).
TEST(Laws, PaperExperimentRunsWithEveryLaw) {
  TempDir dir("laws-paper");
  std::map<std::string, double> asv;
  for (const std::string law : {"acc", "cacc", "linear", "idm", "expression"}) {
    const auto run = RunCli("run " + Q(PaperDir() / ("experiment_law_" + law + ".xml")) +
                            " --attacks " + Q(PaperDir() / "attacks" / "case5.xml") +
                            " --trajectories none --no-progress --out " + Q(dir / law));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const auto j = Summary(dir / law);
    EXPECT_EQ(j["collisions"].size(), 1u) << law << ": v2 hits v1";
    asv[law] = j["asv_mps"].get<double>();
  }
  // Regression pins: the Case 5 row of docs/laws.md's table, copied from this tool's own runs
  // (not an independent reference). What they stand for is checked independently elsewhere:
  // ACC and CACC drive like SUMO's own (the side-by-side tests above), the IDM law is the
  // seed's eq. 3.4-3.5 (tests/model/idm_test.cpp), the linear and expression laws their formulas
  // (linear_test.cpp, expression_law_test.cpp), and every run here is the real pipeline on SUMO.
  EXPECT_NEAR(asv["acc"], 0.8657, 1e-3);
  EXPECT_NEAR(asv["cacc"], 0.4690, 1e-3);
  EXPECT_NEAR(asv["idm"], 6.0956, 1e-3);
  EXPECT_NEAR(asv["linear"], 2.0616, 1e-3);
  EXPECT_NEAR(asv["expression"], 2.6024, 1e-3);
  // "The laws give different numbers": no two of the five agree.
  for (const auto& [a, x] : asv) {
    for (const auto& [b, y] : asv) {
      if (a < b) EXPECT_GT(std::fabs(x - y), 1e-3) << a << " and " << b;
    }
  }
}

TEST(Laws, RefusesWhatAModelDoesNotRead) {
  TempDir dir("laws-bad");
  WriteSideBySide(dir.path(), "ACC", std::string(kAcc) + " k1=\"0.02\"/>");
  auto run = RunCli("run " + Q(dir / "e.xml") + " --out " + Q(dir / "out"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("e.xml:3"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("k1"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  WriteSideBySide(dir.path(), "CACC", std::string(kCacc) + " beaconLoss=\"1\"/>");
  run = RunCli("run " + Q(dir / "e.xml") + " --out " + Q(dir / "out"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("beaconLoss"), std::string::npos) << run.output;
  // CACC's gains are per step: an ODE run at another step is refused before it starts.
  run = RunCli("run " + Q(PlatoonDir() / "experiment.xml") + " --engine ode --dt 0.05 --out " +
               Q(dir / "out"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("per-step gains"), std::string::npos) << run.output;
  WriteSideBySide(dir.path(), "ACC",
                  "<controller id=\"c\" model=\"expression\" accel=\"k*(s-20)\" parameters=\"k\"/>");
  run = RunCli("run " + Q(dir / "e.xml") + " --out " + Q(dir / "out"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("expected name=number"), std::string::npos) << run.output;
}

// sumoSemantics, collisionAvoidanceOverride and beyondEmergencyDecel are checked at load, with
// file:line, and only models that have SUMO's override take the first two.
TEST(Laws, RefusesBadSumoSemanticsAttributes) {
  TempDir dir("laws-bad-semantics");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {std::string(kAcc) + " sumoSemantics=\"yes\"/>",
       "sumoSemantics=\"yes\", expected true or false"},
      {std::string(kCacc) + " collisionAvoidanceOverride=\"-1\"/>", "collisionAvoidanceOverride"},
      {std::string(kAcc) + " beyondEmergencyDecel=\"warn\"/>", "expected error or count"},
      {"<controller id=\"c\" model=\"OVRV\" sumoSemantics=\"true\"/>", "sumoSemantics"}};
  for (const auto& [controller, message] : bad) {
    WriteSideBySide(dir.path(), "ACC", controller);
    const auto run = RunCli("run " + Q(dir / "e.xml") + " --out " + Q(dir / "out"));
    EXPECT_EQ(run.exit_code, 2) << controller << run.output;
    EXPECT_NE(run.output.find("e.xml:3"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(message), std::string::npos) << run.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  }
  // The cap applies once per step: an integrator between samples cannot apply it.
  WriteText(dir / "p.xml",
            "<experiment>\n  <sumo config=\"" + (PaperDir() / "paper.sumocfg").string() +
                "\" step-length=\"0.1\" end=\"20\"/>\n"
                "  <controller id=\"c\" model=\"ACC\" sumoSemantics=\"true\" decelMax=\"2.5\"/>\n"
                "  <acc vehicles=\"v2\" controller=\"c\"/>\n"
                "  <profile vehicles=\"v1\" speed=\"21\"/>\n</experiment>\n");
  const auto rk4 = RunCli("run " + Q(dir / "p.xml") + " --engine ode --integrator rk4 --out " +
                          Q(dir / "out"));
  EXPECT_EQ(rk4.exit_code, 2) << rk4.output;
  EXPECT_NE(rk4.output.find("sumoSemantics"), std::string::npos) << rk4.output;
  const auto euler = RunCli("run " + Q(dir / "p.xml") + " --engine ode --no-progress --out " +
                            Q(dir / "out"));
  EXPECT_EQ(euler.exit_code, 0) << euler.output;
}

}  // namespace
}  // namespace accattack
