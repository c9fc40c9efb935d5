#include "cli/reproduce_mitigation.h"

#include <iostream>
#include <optional>

#include "io/experiment.h"
#include "util/error.h"
#include "session/run.h"
#include "session/run_options.h"

namespace accattack::cli {

nlohmann::ordered_json RunInMemory(const Experiment& exp, const std::string& command_line) {
  RunOptions opt;  // in memory: no folder, no trajectories
  opt.command_line = command_line;
  opt.trajectories = TrajectoryFilter::kNone;
  return RunExperiment(exp, EngineArgs{}, opt);  // embedded SUMO
}

std::vector<MitigationCase> RunMitigationCases(const std::filesystem::path& experiment,
                                               const std::vector<std::filesystem::path>& cases,
                                               const std::string& command_line) {
  const std::vector<std::optional<FallbackKind>> actions = {
      std::nullopt, FallbackKind::kTakeover, FallbackKind::kConservative, FallbackKind::kFusion,
      FallbackKind::kBrake};
  // Load every run's experiment first: bad input stops before any run.
  std::vector<Experiment> exps;
  std::vector<MitigationCase> out;
  for (const auto& c : cases) {
    for (const auto& action : actions) {
      Experiment exp = LoadExperiment(experiment, c);
      if (!exp.mitigation) {
        throw InvalidInput(experiment.string() + ": no <mitigation> element (reproduce runs it "
                           "with each action)");
      }
      if (action) {
        SetMitigationAction(exp, *action);
      } else {
        exp.mitigation.reset();
      }
      exps.push_back(std::move(exp));
      MitigationCase mc;
      mc.name = c.stem().string();
      mc.action = action ? ToString(*action) : "none";
      out.push_back(std::move(mc));
    }
  }
  for (size_t i = 0; i < exps.size(); ++i) {
    out[i].summary = RunInMemory(exps[i], command_line);
    std::cout << "ran " << out[i].name << " with mitigation " << out[i].action << "\n";
  }
  return out;
}

}  // namespace accattack::cli
