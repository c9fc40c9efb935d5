// reproduce's platoon section (issue 32, docs/platoon.md): the sinusoidal-leader platoon under
// every controller of a scenario's sine/ folder, the jamming benchmark and the message-attack
// catalogue, each run on embedded SUMO in memory and measured from its rows.
#include "cli/reproduce_platoon.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/reproduce_platoon_measure.h"
#include "io/out_dir.h"
#include "session/run.h"
#include "util/error.h"
#include "util/file_status.h"

namespace accattack::cli {

namespace fs = std::filesystem;

namespace {

// The .xml files of `dir` whose name starts with `prefix`, by name, "baseline.xml" first.
std::vector<fs::path> XmlFiles(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> files;
  if (!IsDirectory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && e.path().extension() == ".xml" && name.rfind(prefix, 0) == 0) {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return std::make_pair(a.stem() != "baseline", a) < std::make_pair(b.stem() != "baseline", b);
  });
  return files;
}

std::string LawName(const Experiment& exp) {
  std::string out;
  for (const auto& [id, spec] : exp.controllers) out += (out.empty() ? "" : ", ") + spec.model;
  return out;
}

std::string DescribeAttacks(const AttackSet& set) {
  std::ostringstream ss;
  for (const auto& a : set.attacks) {
    if (ss.tellp() > 0) ss << "; ";
    ss << a->Describe() << " on [" << a->window().begin << ", " << a->window().end << ") s";
  }
  return ss.tellp() > 0 ? ss.str() : "-";
}

PlatoonRun Load(const fs::path& experiment, const std::optional<fs::path>& attacks,
                PlatoonPlan& plan) {
  PlatoonRun r;
  r.exp = LoadExperiment(experiment, attacks);
  if (!r.exp.metrics) {
    throw InvalidInput(experiment.string() + ": the platoon section needs a <metrics> element "
                       "(its asvBegin/asvEnd window and referenceSpeed are the string-stability "
                       "window and v*)");
  }
  r.law = LawName(r.exp);
  r.experiment = experiment.filename().string();
  r.case_name = attacks ? attacks->stem().string() : "none";
  r.attack = DescribeAttacks(r.exp.attacks);
  plan.inputs.push_back(experiment);
  for (const auto& f : ExperimentInputs(r.exp)) plan.inputs.push_back(f);
  return r;
}

struct Measured {
  PlatoonMeasures m;
  PlatoonSafety safety;
  nlohmann::ordered_json summary;
};

Measured Run(const PlatoonRun& r, const std::string& command_line) {
  const MetricsSpec& w = *r.exp.metrics;
  PlatoonCollector collect(w.asv_begin, w.asv_end, w.reference_speed);
  RunOptions opt;  // in memory: no folder, no trajectories
  opt.command_line = command_line;
  opt.trajectories = TrajectoryFilter::kNone;
  opt.on_row = [&collect](const TrajectoryRow& row, long) { collect.Add(row); };
  Measured out;
  out.summary = RunExperiment(r.exp, EngineArgs{}, opt);  // embedded SUMO
  out.m = collect.Finish();
  out.safety = ReadPlatoonSafety(out.summary);
  std::cout << "ran platoon " << r.law << " under " << r.case_name << "\n";
  return out;
}

std::string F(const char* fmt, double x) {
  if (std::isnan(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string Collisions(const PlatoonSafety& s) {
  if (s.collisions == 0) return "0";
  return std::to_string(s.collisions) + " (first " + F("%.1f", s.first_collision_s) + " s)";
}

std::string Ttc(const PlatoonSafety& s) {
  return std::isnan(s.min_ttc_s) ? "none" : F("%.2f", s.min_ttc_s);
}

// "2.77 1.78 ... (p0 ... p7)": each vehicle's amplitude, front first.
std::string Amplitudes(const PlatoonMeasures& m, const std::vector<double>& amp) {
  std::string out;
  for (size_t i = 0; i < amp.size(); ++i) out += (i ? " " : "") + F("%.2f", amp[i]);
  return out + " (" + (m.vehicles.empty() ? "" : m.vehicles.front() + " … " + m.vehicles.back()) + ")";
}

std::string SineTable(const PlatoonPlan& plan, const std::vector<Measured>& runs) {
  std::ostringstream md;
  const MetricsSpec& w = *plan.sine.front().exp.metrics;
  md << "\n### Sinusoidal leader, per controller\n\n"
     << "Speed error amplitude A_i = max |v_i − v*| (v* = " << F("%.2f", w.reference_speed)
     << " m/s) and spacing error amplitude E_i = max |s_i − s_eq(v_i)| (the law's equilibrium) "
     << "of each vehicle over [" << w.asv_begin << ", " << w.asv_end << ") s, front first; "
     << "string-stable as measured when every A_i / A_{i−1} ≤ 1. Min spacing, min TTC and "
     << "collisions over the whole run.\n\n"
     << "| controller | leader speed [m/s] | follower speeds [m/s] | max A_i/A_{i−1} | A_last/A_0 "
        "| max E_i/E_{i−1} (i ≥ 2) | string-stable | min spacing [m] | min TTC [s] | collisions |"
        " A_i [m/s] | E_i [m] |\n"
     << "|---|---|---|---:|---:|---:|---|---:|---:|---|---|---|\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const PlatoonMeasures& m = runs[i].m;
    md << "| " << plan.sine[i].law << " | " << F("%.2f", m.leader_speed_min) << "–"
       << F("%.2f", m.leader_speed_max) << " | " << F("%.2f", m.follower_speed_min) << "–"
       << F("%.2f", m.follower_speed_max) << " | " << F("%.3f", m.SpeedGain()) << " | "
       << F("%.3f", m.StringSpeedGain()) << " | " << F("%.3f", m.SpacingGain()) << " | "
       << (m.SpeedGain() <= 1.0 ? "yes" : "no") << " | " << F("%.2f", m.min_spacing) << " | "
       << Ttc(runs[i].safety) << " | " << Collisions(runs[i].safety) << " | "
       << Amplitudes(m, m.speed_amp) << " | " << Amplitudes(m, m.spacing_amp) << " |\n";
  }
  return md.str();
}

std::string JamTable(const PlatoonPlan& plan, const std::vector<Measured>& sine,
                     const std::vector<Measured>& jam) {
  std::ostringstream md;
  md << "\n### Jamming benchmark\n\n"
     << "Each controller without an attack (none) and under each barrage-jamming window on "
        "the followers' law links; A and E as above.\n\n"
     << "| controller | jamming | collisions | min spacing [m] | min TTC [s] | max A_i/A_{i−1} "
        "| A_last/A_0 | max E_i/E_{i−1} (i ≥ 2) |\n"
     << "|---|---|---|---:|---:|---:|---:|---:|\n";
  auto row = [&md](const PlatoonRun& r, const Measured& x) {
    md << "| " << r.law << " | " << r.case_name << " | " << Collisions(x.safety) << " | "
       << F("%.2f", x.m.min_spacing) << " | " << Ttc(x.safety) << " | "
       << F("%.3f", x.m.SpeedGain()) << " | " << F("%.3f", x.m.StringSpeedGain()) << " | "
       << F("%.3f", x.m.SpacingGain()) << " |\n";
  };
  for (size_t i = 0; i < sine.size(); ++i) {
    row(plan.sine[i], sine[i]);
    for (size_t j = 0; j < jam.size(); ++j) {
      if (plan.jam[j].experiment == plan.sine[i].experiment) row(plan.jam[j], jam[j]);
    }
  }
  md << "\nJamming windows:\n\n";
  std::vector<std::string> seen;
  for (const auto& r : plan.jam) {
    if (std::find(seen.begin(), seen.end(), r.case_name) != seen.end()) continue;
    seen.push_back(r.case_name);
    md << "- " << r.case_name << ": " << r.attack << "\n";
  }
  return md.str();
}

// A detector's first alarm [s], its delay after the attack's onset [s] and its false alarms:
// "51.0 / 1.0 / 0", "none / - / 0".
std::string AlarmCell(const nlohmann::ordered_json& summary, const std::string& id) {
  if (!summary.contains("detection") || !summary["detection"].contains(id)) return "-";
  const auto& d = summary["detection"][id];
  auto num = [](const nlohmann::ordered_json& j, const char* none) {
    return j.is_number() ? F("%.1f", j.get<double>()) : std::string(none);
  };
  return num(d["first_alarm_s"], "none") + " / " + num(d["delay_s"], "-") + " / " +
         std::to_string(d.value("false_alarms", 0L));
}

std::string MessageTable(const PlatoonPlan& plan, const std::vector<Measured>& runs) {
  std::vector<std::string> detectors;
  for (const auto& d : plan.messages.front().exp.detectors) detectors.push_back(d.id);
  std::ostringstream md;
  md << "\n### Message-attack catalogue\n\n"
     << "Each message attack on " << plan.messages.front().law
     << " (sine/detect.xml: sensor noise and the detectors on every follower); per detector its "
        "first alarm on any vehicle [s] / the first alarm at or after the attack's onset minus "
        "the onset [s] / its false alarms (onsets on a vehicle not attacked at that step; "
        "summary.json detection).\n\n| attack | what | collisions | min spacing [m] | min TTC [s] |";
  for (const auto& d : detectors) md << " " << d << " |";
  md << "\n|---|---|---|---:|---:|";
  for (size_t i = 0; i < detectors.size(); ++i) md << "---|";
  md << "\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    md << "| " << plan.messages[i].case_name << " | " << plan.messages[i].attack << " | "
       << Collisions(runs[i].safety) << " | " << F("%.2f", runs[i].m.min_spacing) << " | "
       << Ttc(runs[i].safety) << " |";
    for (const auto& d : detectors) md << " " << AlarmCell(runs[i].summary, d) << " |";
    md << "\n";
  }
  return md.str();
}

}  // namespace

PlatoonPlan LoadPlatoonPlan(const fs::path& scenario) {
  PlatoonPlan plan;
  const fs::path dir = scenario / "sine";
  if (!IsDirectory(dir)) return plan;
  const std::vector<fs::path> laws = XmlFiles(dir, "experiment_");
  if (laws.empty()) throw InvalidInput(dir.string() + ": no experiment_*.xml (one per controller)");
  for (const auto& law : laws) plan.sine.push_back(Load(law, std::nullopt, plan));
  for (const auto& law : laws) {
    for (const auto& jam : XmlFiles(dir / "jam", "")) plan.jam.push_back(Load(law, jam, plan));
  }
  const std::vector<fs::path> messages = XmlFiles(dir / "messages", "");
  if (!messages.empty()) {
    if (!IsRegularFile(dir / "detect.xml")) {
      throw InvalidInput((dir / "messages").string() + ": the catalogue needs " +
                         (dir / "detect.xml").string());
    }
    for (const auto& m : messages) plan.messages.push_back(Load(dir / "detect.xml", m, plan));
  }
  return plan;
}

std::string RunPlatoonSection(const PlatoonPlan& plan, const std::string& command_line) {
  if (plan.empty()) return std::string();
  auto run_all = [&command_line](const std::vector<PlatoonRun>& runs) {
    std::vector<Measured> out;
    for (const auto& r : runs) out.push_back(Run(r, command_line));
    return out;
  };
  const std::vector<Measured> sine = run_all(plan.sine);
  const std::vector<Measured> jam = run_all(plan.jam);
  const std::vector<Measured> messages = run_all(plan.messages);
  std::string md =
      "\n## Platoon (issue 32)\n\nThe sine/ folder's runs on embedded SUMO (docs/platoon.md).\n";
  if (!sine.empty()) md += SineTable(plan, sine);
  if (!jam.empty()) md += JamTable(plan, sine, jam);
  if (!messages.empty()) md += MessageTable(plan, messages);
  return md;
}

}  // namespace accattack::cli
