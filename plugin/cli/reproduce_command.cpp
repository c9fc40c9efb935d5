// acc-attack reproduce SCENARIO_DIR [--out DIR]: runs the baseline and every attack case of a
// scenario folder (experiment.xml + attacks/*.xml), then draws the figures and writes report.md.
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "check/check.h"
#include "cli/commands.h"
#include "session/run.h"
#include "session/run_options.h"
#include "io/experiment.h"
#include "io/out_dir.h"
#include "io/run_dir.h"
#include "report/figures.h"
#include "report/report.h"
#include "cli/reproduce_laws.h"
#include "cli/reproduce_mitigation.h"
#include "cli/reproduce_platoon.h"
#include "cli/reproduce_safety.h"
#include "util/error.h"
#include "util/file_status.h"

namespace accattack::cli {

namespace fs = std::filesystem;

namespace {

// baseline first, then the other attack files in natural order (case2 before case10).
std::vector<fs::path> CaseFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (IsDirectory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".xml") files.push_back(e.path());
    }
  }
  auto key = [](const fs::path& p) {
    const std::string stem = p.stem().string();
    size_t digits = stem.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
    const long n = digits < stem.size() ? std::stol(stem.substr(digits)) : -1;
    return std::make_tuple(stem != "baseline", stem.substr(0, digits), n, stem);
  };
  std::sort(files.begin(), files.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return files;
}

std::string Describe(const AttackSet& set) {
  std::ostringstream ss;
  for (const auto& a : set.attacks) {
    if (ss.tellp() > 0) ss << "; ";
    ss << ToString(a->type()) << " ";
    if (a->Plain() && !a->FalsifiesV2v() && !a->message()) {
      ss << "g1 = " << (a->g1() ? a->g1()->text() : "none") << ", g2 = " << (a->g2() ? a->g2()->text() : "none");
    } else {
      ss << a->Describe();  // a profile, the consistent pair (issue 21), V2V, a message attack
    }
    ss << " on [" << a->window().begin << ", " << a->window().end << ") s";
  }
  return ss.str();
}

struct ReproduceArgs {
  std::string scenario;
  std::optional<std::string> out;
  bool force = false;
};

// The scenario folder, its cases and their experiments, loaded before any run.
struct Reproduction {
  fs::path scenario;
  fs::path name;  // the scenario folder's name
  fs::path out;
  fs::path experiment;
  std::vector<fs::path> cases;
  std::vector<Experiment> exps;
  PlatoonPlan platoon;  // the sine/ folder's runs (issue 32; empty without one)
};

// Loads everything first: bad input stops the command before any run.
Reproduction LoadReproduction(const ReproduceArgs& args) {
  Reproduction r;
  r.scenario = args.scenario;
  r.name = fs::weakly_canonical(r.scenario).filename();
  r.out = args.out ? fs::path(*args.out) : fs::path("results") / r.name;
  r.experiment = r.scenario / "experiment.xml";
  if (!IsRegularFile(r.experiment)) {
    throw InvalidInput(r.scenario.string() + ": no experiment.xml");
  }
  r.cases = CaseFiles(r.scenario / "attacks");
  if (r.cases.empty()) throw InvalidInput(r.scenario.string() + ": no attacks/*.xml");
  FindGnuplot();  // say what to install before running anything
  for (const auto& c : r.cases) r.exps.push_back(LoadExperiment(r.experiment, c));
  r.platoon = LoadPlatoonPlan(r.scenario);
  return r;
}

// Checks every folder the command will write, before the first run, and makes the report's.
OutDirRules PrepareOutDirs(const Reproduction& r, bool force) {
  OutDirRules rules{{r.experiment, r.scenario / "experiment_detect.xml",
                     r.scenario / "experiment_mitigate.xml", r.scenario / "experiment_brake.xml"},
                    force};
  for (const auto& e : r.exps) {
    for (const auto& f : ExperimentInputs(e)) rules.inputs.push_back(f);
  }
  for (const auto& f : r.platoon.inputs) rules.inputs.push_back(f);
  CheckOutDir(r.out, OutKind::kReport, rules);
  for (const auto& c : r.cases) {  // every folder it will write, before the first run
    CheckOutDir(r.out / c.stem(), OutKind::kRun, rules);
    CheckOutDir(r.out / "detect" / c.stem(), OutKind::kRun, rules);
  }
  CheckOutDir(r.out / "figures", OutKind::kFigures, rules);
  MakeOutDir(r.out, OutKind::kReport, rules);
  return rules;
}

struct CaseRuns {
  std::vector<RunData> runs;
  std::vector<ReportCaseInfo> info;
  std::vector<size_t> stealthy_runs;  // cases whose attacks are all in the stealth set
};

// Every case on embedded SUMO, with its attacks described and checked against the stealth set.
CaseRuns RunCases(const Reproduction& r, bool force, const std::string& command_line) {
  CaseRuns c;
  for (size_t i = 0; i < r.cases.size(); ++i) {
    RunOptions opt;
    opt.out_dir = r.out / r.cases[i].stem();
    opt.force = force;
    opt.command_line = command_line;
    RunExperiment(r.exps[i], EngineArgs{}, opt);  // embedded SUMO
    std::cout << "ran " << r.cases[i].stem().string() << " -> " << opt.out_dir.string() << "\n";
    c.runs.push_back(ReadRunData(opt.out_dir));
    ReportCaseInfo ci;
    ci.attack = Describe(r.exps[i].attacks);
    if (!r.exps[i].attacks.attacks.empty()) {
      const CheckReport check = CheckAttacks(r.exps[i].attacks, &r.exps[i], CheckOptions{});
      bool all_in = true;
      for (const auto& a : check.attacks) {
        ci.stealth += (ci.stealth.empty() ? "" : "; ") + a.set.verdict;
        all_in = all_in && a.set.in_set;
      }
      if (all_in) c.stealthy_runs.push_back(i);
    }
    c.info.push_back(std::move(ci));
  }
  return c;
}

// Detection (issue 14): the same cases with noise and detectors, when the scenario has an
// experiment_detect.xml; the report's section (empty without one).
std::string RunDetection(const Reproduction& r, const std::vector<size_t>& stealthy_runs,
                         bool force, const std::string& command_line) {
  const fs::path detect_experiment = r.scenario / "experiment_detect.xml";
  if (!IsRegularFile(detect_experiment)) return std::string();
  std::vector<DetectionCase> dcases;
  for (size_t i = 0; i < r.cases.size(); ++i) {
    const Experiment dexp = LoadExperiment(detect_experiment, r.cases[i]);
    RunOptions opt;
    opt.out_dir = r.out / "detect" / r.cases[i].stem();
    opt.force = force;
    opt.command_line = command_line;
    DetectionCase dc;
    dc.name = r.cases[i].stem().string();
    dc.summary = RunExperiment(dexp, EngineArgs{}, opt);
    dc.stealth = dexp.attacks.attacks.empty() ? "-"
                 : std::find(stealthy_runs.begin(), stealthy_runs.end(), i) != stealthy_runs.end()
                     ? "in C"
                     : "not in C";
    dcases.push_back(std::move(dc));
    std::cout << "ran " << r.cases[i].stem().string() << " with detectors -> "
              << opt.out_dir.string() << "\n";
  }
  return FormatDetectionSection(dcases, "experiment_detect.xml");
}

int RunReproduce(const ReproduceArgs& args, const std::string& command_line) {
  const Reproduction r = LoadReproduction(args);
  const OutDirRules rules = PrepareOutDirs(r, args.force);
  const CaseRuns c = RunCases(r, args.force, command_line);
  std::string detection = RunDetection(r, c.stealthy_runs, args.force, command_line);
  // Mitigation (issue 22): with an experiment_mitigate.xml, each case without and
  // with each fallback action (kept in memory).
  const fs::path mitigate_experiment = r.scenario / "experiment_mitigate.xml";
  if (IsRegularFile(mitigate_experiment)) {
    detection += FormatMitigationSection(
        RunMitigationCases(mitigate_experiment, r.cases, command_line),
        "experiment_mitigate.xml");
  }
  // Safety (issue 31): with an experiment_brake.xml, each case without and with its
  // emergency-brake probe (kept in memory).
  const fs::path brake_experiment = r.scenario / "experiment_brake.xml";
  if (IsRegularFile(brake_experiment)) {
    std::string probe;
    const std::vector<SafetyCase> safety =
        RunSafetyCases(brake_experiment, r.cases, command_line, probe);
    detection += FormatSafetySection(safety, "experiment_brake.xml", probe);
  }
  // Laws (issue 23): with experiment_law_*.xml, each case under every law (kept in memory).
  const std::vector<LawCase> laws = RunLawCases(r.scenario, r.cases, command_line);
  if (!laws.empty()) detection += FormatLawSection(laws);
  // Platoon (issue 32): with a sine/ folder, its controllers, jamming and message attacks.
  detection += RunPlatoonSection(r.platoon, command_line);
  const FigureFiles figs =
      DrawFigures(c.runs, c.stealthy_runs, MakeOutDir(r.out / "figures", OutKind::kFigures, rules));
  const fs::path report = r.out / "report.md";
  WriteFileAtomically(report, FormatReport("acc-attack report: " + r.name.string(), c.runs,
                                           c.info, figs, report, command_line) +
                                  detection);
  std::cout << "wrote " << report.string() << "\n";
  return 0;
}

}  // namespace

Command AddReproduceCommand(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run a scenario folder's baseline and attack cases (experiment.xml, attacks/*.xml), draw "
      "the figures and write DIR/report.md");
  cmd->add_option("scenario", args->scenario, "Scenario folder, e.g. scenarios/paper")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output folder (default results/<scenario name>)");
  AddForceFlag(cmd, args->force);
  return {cmd, [args, command_line]() { return RunReproduce(*args, command_line); }};
}

}  // namespace accattack::cli
