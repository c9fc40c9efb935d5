// Surrogate safety measures on real runs (issue 31): summary.json's min TTC, TET, TIT and max
// DRAC equal an independent computation from trajectories.csv, on the ODE engine and embedded
// SUMO; SUMO's own SSM device agrees with them on the paper string.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace accattack {
namespace {

using Json = nlohmann::json;
using testing::PaperDir;

constexpr double kRange = 100.0;  // experiment_safety.xml's range [m]

struct SafetyRun {
  Json summary;
  testing::CsvTable csv;
  std::filesystem::path dir;
};

// experiment_safety.xml with TTC threshold `ttc`, written with absolute paths into `dir`.
std::filesystem::path SafetyExperiment(const testing::TempDir& dir, const std::string& ttc) {
  std::string xml = testing::ReadText(PaperDir() / "experiment_safety.xml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t p = xml.find(from);
    if (p == std::string::npos) throw std::runtime_error("experiment_safety.xml has no " + from);
    xml.replace(p, from.size(), to);
  };
  replace("config=\"paper.sumocfg\"", "config=\"" + (PaperDir() / "paper.sumocfg").string() + "\"");
  replace("file=\"attacks/baseline.xml\"",
          "file=\"" + (PaperDir() / "attacks" / "baseline.xml").string() + "\"");
  replace("ttc=\"3\"", "ttc=\"" + ttc + "\"");
  const auto path = dir / ("experiment_safety_" + ttc + ".xml");
  testing::WriteText(path, xml);
  return path;
}

SafetyRun RunCase(const testing::TempDir& dir, const std::filesystem::path& experiment,
              const std::string& attack, const std::string& engine) {
  SafetyRun r;
  r.dir = dir / (attack + "-" + engine + "-" + experiment.stem().string());
  const auto res = testing::RunCli("run " + testing::Q(experiment) + " --attacks " +
                                   testing::Q(PaperDir() / "attacks" / (attack + ".xml")) +
                                   " --engine " + engine + " --out " + testing::Q(r.dir) +
                                   " --no-progress");
  EXPECT_EQ(res.exit_code, 0) << res.output;
  r.summary = Json::parse(testing::ReadText(r.dir / "summary.json"));
  r.csv = testing::ReadCsv(r.dir / "trajectories.csv");
  return r;
}

double Cell(const std::string& text) {
  return text.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(text);
}

// The definitions of docs/metrics.md, written again from the CSV's own columns.
struct Independent {
  double min_ttc = NAN, min_perceived = NAN, max_drac = NAN, tet = 0.0, tit = 0.0;
  double last_t = NAN;
  long rows = 0, ttc_cells_checked = 0;
};

double Ttc(double s, double dv) {
  if (std::isnan(s) || std::isnan(dv) || s > kRange) return NAN;
  if (s <= 0.0) return 0.0;
  return dv < 0.0 ? s / -dv : NAN;
}

// One vehicle's measures from trajectories.csv (its rows in time order), and a check of its
// ttc_s cells against the same definition.
Independent FromCsv(const testing::CsvTable& csv, const std::string& vehicle, double ttc_star,
                    bool acc = true) {
  const size_t t = csv.Column("time"), id = csv.Column("vehicle"), s = csv.Column("spacing_m"),
               dv = csv.Column("rel_speed_mps"), ps = csv.Column("perceived_spacing_m"),
               pdv = csv.Column("perceived_rel_speed_mps"), cell = csv.Column("ttc_s");
  Independent in;
  for (const auto& row : csv.rows) {
    if (row[id] != vehicle) continue;
    const double time = std::stod(row[t]);
    const double dt = in.rows++ > 0 ? time - in.last_t : 0.0;
    in.last_t = time;
    const double gap = Cell(row[s]), rel = Cell(row[dv]);
    const double ttc = Ttc(gap, rel);
    if (!acc) {
      EXPECT_EQ(row[cell], "") << vehicle << " at " << row[t];  // ACC rows only
    } else if (std::isnan(ttc)) {
      EXPECT_EQ(row[cell], "") << vehicle << " at " << row[t];
    } else {
      EXPECT_NEAR(Cell(row[cell]), ttc, 1e-9 * ttc) << vehicle << " at " << row[t];
      ++in.ttc_cells_checked;
    }
    if (!std::isnan(ttc)) {
      if (!(ttc >= in.min_ttc)) in.min_ttc = ttc;
      if (ttc < ttc_star) {
        in.tet += dt;
        in.tit += dt * (ttc_star - ttc);
      }
    }
    if (!std::isnan(gap) && gap > 0.0 && gap <= kRange && !std::isnan(rel)) {
      const double drac = rel < 0.0 ? rel * rel / (2.0 * gap) : 0.0;
      if (!(drac <= in.max_drac)) in.max_drac = drac;
    }
    const double pttc = Ttc(Cell(row[ps]), Cell(row[pdv]));
    if (!std::isnan(pttc) && !(pttc >= in.min_perceived)) in.min_perceived = pttc;
  }
  return in;
}

double JsonNumber(const Json& j) { return j.is_null() ? NAN : j.get<double>(); }

void ExpectSame(double ours, double independent, const std::string& what) {
  if (std::isnan(independent)) {
    EXPECT_TRUE(std::isnan(ours)) << what << ": " << ours;
  } else {
    EXPECT_NEAR(ours, independent, 1e-6) << what;
  }
}

void ExpectSummaryMatchesCsv(const SafetyRun& r, double ttc_star, const std::string& what) {
  const Json& v2 = r.summary["safety"]["vehicles"]["v2"];
  const Independent in = FromCsv(r.csv, "v2", ttc_star);
  ASSERT_GT(in.rows, 1000) << what;
  ExpectSame(JsonNumber(v2["min_ttc_s"]), in.min_ttc, what + " min TTC");
  ExpectSame(JsonNumber(v2["min_perceived_ttc_s"]), in.min_perceived, what + " min perceived TTC");
  ExpectSame(JsonNumber(v2["max_drac_mps2"]), in.max_drac, what + " max DRAC");
  EXPECT_NEAR(v2["tet_s"].get<double>(), in.tet, 1e-6) << what << " TET";
  EXPECT_NEAR(v2["tit_s2"].get<double>(), in.tit, 1e-6) << what << " TIT";
  const Json& net = r.summary["safety"]["network"];
  EXPECT_EQ(net["acc_vehicles"], 1) << what;
  ExpectSame(JsonNumber(net["min_ttc_s"]), in.min_ttc, what + " network min TTC");
  EXPECT_NEAR(net["tet_s"].get<double>(), in.tet, 1e-6) << what;
}

class SafetyRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("safety");
    const auto exp = SafetyExperiment(*dir_, "3");
    for (const char* c : {"case3", "case5"}) {
      for (const char* e : {"ode", "sumo"}) runs_[std::string(c) + "/" + e] = RunCase(*dir_, exp, c, e);
    }
    runs_["case5/traci"] = RunCase(*dir_, exp, "case5", "traci");
  }
  static void TearDownTestSuite() {
    runs_.clear();
    delete dir_;
  }
  static inline testing::TempDir* dir_ = nullptr;
  static inline std::map<std::string, SafetyRun> runs_;
};

TEST_F(SafetyRuns, SummaryEqualsAnIndependentComputationFromTrajectories) {
  for (const auto& [name, r] : runs_) ExpectSummaryMatchesCsv(r, 3.0, name);
}

// Physics: Case 5 drives v2 into v1 at 59.6 s (the README's table), so its true TTC reaches 0
// and it spends time below 3 s on the way; meanwhile v2 perceives an opening gap (dv' = -4 dv),
// so less of that time shows in what it perceived. Case 3 is collision-free.
TEST_F(SafetyRuns, Case5ClosesToContactWhileV2PerceivesAMargin) {
  for (const char* e : {"ode", "sumo"}) {
    const Json& v2 = runs_.at(std::string("case5/") + e).summary["safety"]["vehicles"]["v2"];
    EXPECT_EQ(JsonNumber(v2["min_ttc_s"]), 0.0) << e;
    EXPECT_GT(v2["tet_s"].get<double>(), 0.5) << e;
    EXPECT_LT(v2["perceived_tet_s"].get<double>(), v2["tet_s"].get<double>()) << e;
    const Json& c3 = runs_.at(std::string("case3/") + e).summary["safety"]["vehicles"]["v2"];
    EXPECT_GT(JsonNumber(c3["min_ttc_s"]), 0.0) << e;
  }
}

// TraCI runs the same as embedded: the same rows, the same measures, the same SSM conflicts (its
// device lists are comma-separated because libtraci starts sumo through a command line).
TEST_F(SafetyRuns, TraciEqualsEmbedded) {
  const SafetyRun& a = runs_.at("case5/sumo");
  const SafetyRun& b = runs_.at("case5/traci");
  EXPECT_EQ(a.summary["safety"], b.summary["safety"]);
  EXPECT_EQ(testing::ReadText(a.dir / "trajectories.csv"), testing::ReadText(b.dir / "trajectories.csv"));
  EXPECT_EQ(b.summary["safety"]["ssm"]["conflicts"].size(), 2u);  // v2 behind v1, v3 behind v2
}

// The columns and the summary block appear only with <safety>: the paper experiment without it
// writes neither (the byte-identical outputs are checked by tools/compare-runs.sh).
TEST_F(SafetyRuns, WithoutSafetyThereIsNoColumnAndNoBlock) {
  testing::TempDir dir("nosafety");
  const auto res = testing::RunCli("run " + testing::Q(PaperDir() / "experiment.xml") +
                                   " --engine ode --out " + testing::Q(dir / "run") + " --no-progress");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  const Json s = Json::parse(testing::ReadText(dir / "run" / "summary.json"));
  EXPECT_FALSE(s.contains("safety"));
  const auto csv = testing::ReadCsv(dir / "run" / "trajectories.csv");
  EXPECT_THROW(csv.Column("ttc_s"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "sumo" / "ssm.xml"));
  EXPECT_TRUE(runs_.at("case3/ode").summary["safety"]["ssm"].is_null());
  EXPECT_FALSE(runs_.at("case3/sumo").summary["safety"]["ssm"].is_null());
  EXPECT_TRUE(std::filesystem::exists(runs_.at("case3/sumo").dir / "sumo" / "ssm.xml"));
}

// SUMO's SSM output against our measures, cases 1-6 on embedded SUMO with a TTC threshold of
// 10 s (more encounters become conflicts). SUMO writes an encounter's extremes over the whole
// encounter; ours are over the whole run, so where ours lie below the threshold the minimum over
// SUMO's conflicts of the pair is ours. Tolerance: docs/metrics.md#sumos-ssm-device.
// SUMO writes the values with 2 decimals (its --precision default): half a unit of the last
// digit, and the times of the extremes are the same steps.
constexpr double kSsmTolerance = 0.005 + 1e-9;

double SsmExtreme(const Json& conflicts, const std::string& ego, const std::string& foe,
                  const char* key, bool min) {
  double best = NAN;
  for (const auto& c : conflicts) {
    if (c["ego"] != ego || c["foe"] != foe || c[key].is_null()) continue;
    const double x = c[key].get<double>();
    if (std::isnan(best) || (min ? x < best : x > best)) best = x;
  }
  return best;
}

TEST(SafetySsm, SumosDeviceAgreesWithOurMeasuresOnThePaperCases) {
  testing::TempDir dir("ssm");
  const auto exp = SafetyExperiment(dir, "10");
  long compared = 0, compared_drac = 0, compared_ode = 0;
  for (const char* c : {"case1", "case2", "case3", "case4", "case5", "case6"}) {
    const SafetyRun r = RunCase(dir, exp, c, "sumo");
    const Json& safety = r.summary["safety"];
    const Json& conflicts = safety["ssm"]["conflicts"];
    ASSERT_TRUE(conflicts.is_array()) << c;
    // The ODE engine computes the same measures itself: on the paper string they agree with
    // SUMO's SSM device as the SUMO run's do (v2 behind v1; DRAC only before any collision).
    const SafetyRun ode = RunCase(dir, exp, c, "ode");
    const Json& ode_v2 = ode.summary["safety"]["vehicles"]["v2"];
    const double sumo_v2_ttc = SsmExtreme(conflicts, "v2", "v1", "min_ttc_s", true);
    const Json& sumo_v2 = safety["vehicles"]["v2"];
    for (const char* key : {"min_ttc_s", "tet_s", "tit_s2", "max_drac_mps2"}) {
      ASSERT_EQ(ode_v2[key].is_null(), sumo_v2[key].is_null()) << c << " " << key;
      if (!ode_v2[key].is_null()) {
        const double x = sumo_v2[key].get<double>();
        EXPECT_NEAR(ode_v2[key].get<double>(), x, 1e-6 * std::max(1.0, std::fabs(x))) << c << " " << key;
      }
    }
    if (!ode_v2["min_ttc_s"].is_null() && ode_v2["min_ttc_s"].get<double>() < 10.0) {
      EXPECT_NEAR(sumo_v2_ttc, ode_v2["min_ttc_s"].get<double>(), kSsmTolerance) << c << " ode";
      ++compared_ode;
    } else {
      EXPECT_TRUE(std::isnan(sumo_v2_ttc)) << c << " ode: SUMO " << sumo_v2_ttc;
    }
    long as_ego = 0;
    for (const auto& k : conflicts) as_ego += k["ego"] == "v2";
    EXPECT_EQ(safety["vehicles"]["v2"]["ssm_conflicts"], as_ego) << c;
    // v2 behind v1 (SUMO type 2) is ours; v3 behind v2 (type 3) is v3's rows in the CSV.
    const Independent v2 = FromCsv(r.csv, "v2", 10.0);
    const Independent v3 = FromCsv(r.csv, "v3", 10.0, /*acc=*/false);
    const std::pair<const Independent*, const char*> pairs[] = {{&v2, "v1"}, {&v3, "v3"}};
    for (const auto& [ours, foe] : pairs) {
      const double sumo_min = SsmExtreme(conflicts, "v2", foe, "min_ttc_s", true);
      if (ours->min_ttc < 10.0) {
        EXPECT_NEAR(sumo_min, ours->min_ttc, kSsmTolerance) << c << " v2/" << foe;
        ++compared;
      } else {
        EXPECT_TRUE(std::isnan(sumo_min)) << c << " v2/" << foe << ": " << sumo_min;
        continue;
      }
      // After a collision (collision.action warn) the two overlap and may pass through each
      // other; SUMO's encounter then takes the other as the follower, ours keeps the leader:
      // DRAC is compared for pairs that never collided (Cases 4 and 5: v3 behind v2).
      bool collided = false;
      for (const auto& k : r.summary["collisions"]) {
        const std::string follower = foe == std::string("v1") ? "v2" : "v3";
        const std::string leader = foe == std::string("v1") ? "v1" : "v2";
        collided = collided || (k["collider"] == follower && k["victim"] == leader);
      }
      if (collided) continue;
      EXPECT_NEAR(SsmExtreme(conflicts, "v2", foe, "max_drac_mps2", false), ours->max_drac,
                  kSsmTolerance)
          << c << " v2/" << foe;
      ++compared_drac;
    }
  }
  // Measured: TTC on 5 pairs (Case 4 v3 1.90 s, Case 5 v3 1.84 s; 0 at the collisions of Cases
  // 5 and 6), DRAC on 2 (Case 4 v3 1.11, Case 5 v3 1.76 m/s^2); the rest never came below 10 s.
  EXPECT_EQ(compared, 5);
  EXPECT_EQ(compared_drac, 2);
  EXPECT_EQ(compared_ode, 2);  // Cases 5 and 6: v2's TTC 0 at its collision with v1
}

}  // namespace
}  // namespace accattack
