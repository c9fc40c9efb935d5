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
#include "cli/reproduce_mitigation.h"
#include "util/error.h"

namespace accattack::cli {

namespace fs = std::filesystem;

namespace {

// baseline first, then the other attack files in natural order (case2 before case10).
std::vector<fs::path> CaseFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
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
    if (a->Plain()) {
      ss << "g1 = " << (a->g1() ? a->g1()->text() : "none") << ", g2 = " << (a->g2() ? a->g2()->text() : "none");
    } else {
      ss << a->Describe();  // a time profile or the consistent pair (issue 21)
    }
    ss << " on [" << a->window().begin << ", " << a->window().end << ") s";
  }
  return ss.str();
}

}  // namespace

Command AddReproduceCommand(CLI::App& app, const std::string& command_line) {
  struct Args {
    std::string scenario;
    std::optional<std::string> out;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run a scenario folder's baseline and attack cases (experiment.xml, attacks/*.xml), draw "
      "the figures and write DIR/report.md");
  cmd->add_option("scenario", args->scenario, "Scenario folder, e.g. scenarios/paper")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output folder (default results/<scenario name>)");
  AddForceFlag(cmd, args->force);
  return {cmd, [args, command_line]() {
            const fs::path scenario = args->scenario;
            const fs::path name = fs::weakly_canonical(scenario).filename();
            const fs::path out = args->out ? fs::path(*args->out) : fs::path("results") / name;
            const fs::path experiment = scenario / "experiment.xml";
            if (!fs::is_regular_file(experiment)) {
              throw InvalidInput(scenario.string() + ": no experiment.xml");
            }
            const auto cases = CaseFiles(scenario / "attacks");
            if (cases.empty()) throw InvalidInput(scenario.string() + ": no attacks/*.xml");
            FindGnuplot();  // say what to install before running anything
            // Load everything first: bad input stops the command before any run.
            std::vector<Experiment> exps;
            for (const auto& c : cases) exps.push_back(LoadExperiment(experiment, c));
            OutDirRules rules{{experiment, scenario / "experiment_detect.xml",
                               scenario / "experiment_mitigate.xml"},
                              args->force};
            for (const auto& e : exps) {
              for (const auto& f : ExperimentInputs(e)) rules.inputs.push_back(f);
            }
            CheckOutDir(out, OutKind::kReport, rules);
            for (const auto& c : cases) {  // every folder it will write, before the first run
              CheckOutDir(out / c.stem(), OutKind::kRun, rules);
              CheckOutDir(out / "detect" / c.stem(), OutKind::kRun, rules);
            }
            CheckOutDir(out / "figures", OutKind::kFigures, rules);
            MakeOutDir(out, OutKind::kReport, rules);

            std::vector<RunData> runs;
            std::vector<ReportCaseInfo> info;
            std::vector<size_t> stealthy_runs;
            for (size_t i = 0; i < cases.size(); ++i) {
              RunOptions opt;
              opt.out_dir = out / cases[i].stem();
              opt.force = args->force;
              opt.command_line = command_line;
              RunExperiment(exps[i], EngineArgs{}, opt);  // embedded SUMO
              std::cout << "ran " << cases[i].stem().string() << " -> " << opt.out_dir.string()
                        << "\n";
              runs.push_back(ReadRunData(opt.out_dir));
              ReportCaseInfo ci;
              ci.attack = Describe(exps[i].attacks);
              if (!exps[i].attacks.attacks.empty()) {
                const CheckReport check = CheckAttacks(exps[i].attacks, &exps[i], CheckOptions{});
                bool all_in = true;
                for (const auto& a : check.attacks) {
                  ci.stealth += (ci.stealth.empty() ? "" : "; ") + a.set.verdict;
                  all_in = all_in && a.set.in_set;
                }
                if (all_in) stealthy_runs.push_back(i);
              }
              info.push_back(std::move(ci));
            }
            // Detection (issue 14): the same cases with noise and detectors, when the scenario
            // has an experiment_detect.xml.
            std::string detection;
            const fs::path detect_experiment = scenario / "experiment_detect.xml";
            if (fs::is_regular_file(detect_experiment)) {
              std::vector<DetectionCase> dcases;
              for (size_t i = 0; i < cases.size(); ++i) {
                const Experiment dexp = LoadExperiment(detect_experiment, cases[i]);
                RunOptions opt;
                opt.out_dir = out / "detect" / cases[i].stem();
                opt.force = args->force;
                opt.command_line = command_line;
                DetectionCase dc;
                dc.name = cases[i].stem().string();
                dc.summary = RunExperiment(dexp, EngineArgs{}, opt);
                dc.stealth = dexp.attacks.attacks.empty() ? "-"
                             : std::find(stealthy_runs.begin(), stealthy_runs.end(), i) != stealthy_runs.end()
                                 ? "in C"
                                 : "not in C";
                dcases.push_back(std::move(dc));
                std::cout << "ran " << cases[i].stem().string() << " with detectors -> "
                          << opt.out_dir.string() << "\n";
              }
              detection = FormatDetectionSection(dcases, "experiment_detect.xml");
            }
            // Mitigation (issue 22): with an experiment_mitigate.xml, each case without and
            // with each fallback action (kept in memory).
            const fs::path mitigate_experiment = scenario / "experiment_mitigate.xml";
            if (fs::is_regular_file(mitigate_experiment)) {
              detection += FormatMitigationSection(
                  RunMitigationCases(mitigate_experiment, cases, command_line),
                  "experiment_mitigate.xml");
            }
            const FigureFiles figs =
                DrawFigures(runs, stealthy_runs, MakeOutDir(out / "figures", OutKind::kFigures, rules));
            const fs::path report = out / "report.md";
            WriteFileAtomically(report, FormatReport("acc-attack report: " + name.string(), runs,
                                                     info, figs, report, command_line) +
                                            detection);
            std::cout << "wrote " << report.string() << "\n";
            return 0;
          }};
}

}  // namespace accattack::cli
