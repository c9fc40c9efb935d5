#pragma once

// Helpers of the ODE engine tests: paper cases, in-memory runs, trajectory tables, and small
// hand-written SUMO scenarios.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/ode/ode_engine.h"
#include "engine/ode/ode_scenario.h"
#include "io/experiment.h"
#include "session/run_session.h"
#include "test_util.h"
#include "util/error.h"

namespace accattack::testing {

// x in scientific notation, whatever std::cout's state.
inline std::string Sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

inline const std::vector<std::string>& PaperCaseNames() {
  static const std::vector<std::string> kNames{"baseline", "case1", "case2", "case3",
                                               "case4",    "case5", "case6"};
  return kNames;
}

inline Experiment LoadPaperCase(const std::string& name) {
  return LoadExperiment(PaperDir() / "experiment.xml", PaperDir() / "attacks" / (name + ".xml"));
}

// A run kept in memory: speeds[k][i] and positions[k][i] for sample k and vehicle ids[i].
struct OdeRun {
  std::vector<std::string> ids;                                  // SUMO's order (sorted)
  std::vector<std::vector<double>> speeds, positions, spacings;  // spacing NaN: no leader
  std::vector<std::vector<char>> attack_active;                  // ACC rows only, else 0
  std::vector<CollisionEvent> collisions;                        // first contact per pair
  OdeRunStats stats;

  size_t Index(const std::string& id) const {
    return static_cast<size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  }
  // First sample whose time is at or after t (collisions cut comparisons there).
  long FirstCollisionSample(double dt) const {
    double t = std::numeric_limits<double>::infinity();
    for (const auto& c : collisions) t = std::min(t, c.time);
    return std::isinf(t) ? static_cast<long>(speeds.size()) : std::lround(t / dt);
  }
};

// The run session over the ODE engine with no folder: every sample kept in memory.
inline OdeRun SimulateInMemory(const Experiment& exp, const OdeOptions& opt,
                               std::optional<double> end = std::nullopt) {
  OdeRun run;
  RunOptions ro;
  ro.end_override = end;
  ro.on_row = [&run](const TrajectoryRow& row, long k) {
    if (static_cast<size_t>(k) >= run.speeds.size()) {
      run.speeds.emplace_back();
      run.positions.emplace_back();
      run.spacings.emplace_back();
      run.attack_active.emplace_back();
    }
    if (k == 0) run.ids.emplace_back(row.vehicle);
    run.speeds[k].push_back(row.speed);
    run.positions[k].push_back(row.pos);
    run.spacings[k].push_back(row.truth.has_leader ? row.truth.s : NAN);
    run.attack_active[k].push_back(row.control && row.control->attack_active ? 1 : 0);
  };
  OdeEngine engine(exp, opt);
  RunSession session(exp, ro, engine);
  const auto summary = session.Run();
  for (const auto& c : summary["collisions"]) {
    run.collisions.push_back({c["time"].get<double>(), c["collider"].get<std::string>(),
                              c["victim"].get<std::string>()});
  }
  run.stats = engine.stats();
  return run;
}

// A run written to a folder, as `acc-attack run --engine ode` does.
inline nlohmann::ordered_json RunOnOde(const Experiment& exp, const OdeOptions& opt,
                                       const RunOptions& ro, OdeRunStats* stats = nullptr) {
  OdeEngine engine(exp, opt);
  RunSession session(exp, ro, engine);
  const auto summary = session.Run();
  if (stats != nullptr) *stats = engine.stats();
  return summary;
}

// Largest speed difference of two runs on the same sampling grid, over samples [0, last).
inline double MaxSpeedDifference(const OdeRun& a, const OdeRun& b, long last) {
  double m = 0.0;
  for (long k = 0; k < last; ++k) {
    for (size_t i = 0; i < a.ids.size(); ++i) {
      m = std::max(m, std::abs(a.speeds[k][i] - b.speeds[k][i]));
    }
  }
  return m;
}

// trajectories.csv as per-vehicle series.
struct Sample {
  double t = 0.0, pos = 0.0, speed = 0.0, spacing = NAN;
};
using Series = std::map<std::string, std::vector<Sample>>;

inline Series ReadSeries(const std::filesystem::path& csv_path) {
  const CsvTable csv = ReadCsv(csv_path);
  const size_t ct = csv.Column("time"), cv = csv.Column("vehicle"), cx = csv.Column("pos_m"),
               cs = csv.Column("speed_mps"), cg = csv.Column("spacing_m");
  Series out;
  for (const auto& r : csv.rows) {
    Sample s;
    s.t = std::stod(r[ct]);
    s.pos = std::stod(r[cx]);
    s.speed = std::stod(r[cs]);
    if (!r[cg].empty()) s.spacing = std::stod(r[cg]);
    out[r[cv]].push_back(s);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Small scenarios written into a folder: a straight net, a route file, a SUMO config and an
// experiment (profile leader "v1" at 20 m/s, ACC "v2", humans after them).

// One straight edge "road" from (0,0) to (length,0) with `lanes` lanes, speed 33.34 m/s; with
// `second_edge`, a second edge "road2" continues it.
inline std::string NetXml(int lanes = 1, double length = 5000.0, bool second_edge = false) {
  std::string lane_xml;
  for (int i = 0; i < lanes; ++i) {
    lane_xml += "    <lane id=\"road_" + std::to_string(i) + "\" index=\"" + std::to_string(i) +
                "\" speed=\"33.34\" length=\"" + std::to_string(length) + "\" shape=\"0.00," +
                std::to_string(-1.6 - 3.2 * i) + " " + std::to_string(length) + "," +
                std::to_string(-1.6 - 3.2 * i) + "\"/>\n";
  }
  std::string xml = "<net version=\"1.9\">\n  <edge id=\"road\" from=\"a\" to=\"b\">\n" + lane_xml +
                    "  </edge>\n";
  if (second_edge) {
    xml +=
        "  <edge id=\"road2\" from=\"b\" to=\"c\">\n    <lane id=\"road2_0\" index=\"0\" "
        "speed=\"33.34\" length=\"1000\" shape=\"0,0 1000,0\"/>\n  </edge>\n";
  }
  return xml + "</net>\n";
}

// A vType element for humans with the paper's IDM (seed Table 1), plus `extra` attributes.
inline std::string HumanVType(const std::string& id = "hdv", const std::string& extra = "") {
  return "<vType id=\"" + id +
         "\" carFollowModel=\"IDM\" length=\"5\" maxSpeed=\"30\" accel=\"1.4\" decel=\"2\" "
         "emergencyDecel=\"2.5\" speedFactor=\"1\" speedDev=\"0\" minGap=\"2\" tau=\"1.5\" "
         "delta=\"4\" " +
         extra + "/>";
}

struct ScenarioText {
  std::string net = NetXml();
  std::string vtypes =
      HumanVType() + "\n<vType id=\"car\" length=\"5\" minGap=\"2\" maxSpeed=\"30\"/>";
  // Vehicles; v1 is the profile leader and v2 the ACC vehicle of the experiment.
  std::string vehicles =
      "<vehicle id=\"v1\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"300\" "
      "departSpeed=\"20\"/>\n"
      "<vehicle id=\"v2\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"250\" "
      "departSpeed=\"20\"/>\n"
      "<vehicle id=\"v3\" type=\"hdv\" route=\"r\" depart=\"0\" departPos=\"200\" "
      "departSpeed=\"20\"/>\n";
  std::string route = "<route id=\"r\" edges=\"road\"/>";
  std::string config_extra;  // more options inside <configuration>
  std::string config_input_extra;
  std::string controller_extra;  // more attributes of the experiment's <controller>
  std::string attacks =
      "<attacks><attack id=\"a\" type=\"additive\" spacing=\"-0.5*s\" vehicles=\"v2\" "
      "begin=\"5\" end=\"10\"/></attacks>";
  double end = 20.0;
};

// Writes the scenario into `dir` and returns the experiment file.
inline std::filesystem::path WriteScenario(const TempDir& dir, const ScenarioText& s) {
  WriteText(dir / "net.xml", s.net);
  WriteText(dir / "routes.xml",
            "<routes>\n" + s.vtypes + "\n" + s.route + "\n" + s.vehicles + "</routes>\n");
  WriteText(dir / "run.sumocfg",
            "<configuration>\n  <input>\n    <net-file value=\"net.xml\"/>\n"
            "    <route-files value=\"routes.xml\"/>\n" +
                s.config_input_extra + "  </input>\n" + s.config_extra + "</configuration>\n");
  WriteText(dir / "attacks.xml", s.attacks);
  WriteText(dir / "experiment.xml",
            "<experiment>\n  <sumo config=\"run.sumocfg\" step-length=\"0.1\" end=\"" +
                FormatNumber(s.end) +
                "\"/>\n  <controller id=\"ovrv\" model=\"OVRV\" k1=\"0.02\" k2=\"0.13\" "
                "eta=\"21.51\" tau=\"1.71\" accelMax=\"1.4\" decelMax=\"2.5\" speedMax=\"30\" " +
                s.controller_extra +
                "/>\n  <acc vehicles=\"v2\" controller=\"ovrv\"/>\n"
                "  <profile vehicles=\"v1\" speed=\"20\"/>\n"
                "  <attacks file=\"attacks.xml\"/>\n</experiment>\n");
  return dir / "experiment.xml";
}

// The InvalidInput message of loading + simulating the scenario with `integrator` ("" if it
// ran).
inline std::string OdeError(const ScenarioText& s, Integrator integrator = Integrator::kEuler) {
  TempDir dir("ode-scenario");
  const auto file = WriteScenario(dir, s);
  try {
    const Experiment exp = LoadExperiment(file);
    OdeOptions opt;
    opt.integrator = integrator;
    SimulateInMemory(exp, opt);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace accattack::testing
