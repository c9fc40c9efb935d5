#include "cli/reproduce_safety.h"

#include <iostream>
#include <sstream>

#include "cli/reproduce_mitigation.h"  // RunInMemory
#include "io/experiment.h"
#include "util/error.h"

namespace accattack::cli {

namespace {

// "v1 brakes at 8 m/s² from 150 s to 10 m/s".
std::string DescribeProbe(const ProbeSpec& p) {
  std::ostringstream s;
  const VehicleSelector& sel = p.select;
  for (size_t i = 0; i < sel.vehicles.size(); ++i) s << (i ? " " : "") << sel.vehicles[i];
  if (!sel.vtype.empty()) s << "vType " << sel.vtype;
  if (sel.share) s << "a share " << *sel.share << " of the vehicles";
  s << " brakes at " << p.decel_mps2 << " m/s² from " << p.at_s << " s to " << p.until_mps << " m/s";
  return s.str();
}

}  // namespace

std::vector<SafetyCase> RunSafetyCases(const std::filesystem::path& experiment,
                                       const std::vector<std::filesystem::path>& cases,
                                       const std::string& command_line, std::string& probe) {
  // Load every run's experiment first: bad input stops before any run.
  std::vector<Experiment> exps;
  std::vector<SafetyCase> out;
  for (const auto& c : cases) {
    for (const bool with_probe : {false, true}) {
      Experiment exp = LoadExperiment(experiment, c);
      if (!exp.safety || exp.probes.size() != 1) {
        throw InvalidInput(experiment.string() + ": reproduce's safety section needs a <safety> "
                           "element and exactly one <probe> (it has " +
                           std::to_string(exp.probes.size()) + ")");
      }
      SafetyCase sc;
      sc.name = c.stem().string();
      sc.brake_at_s = exp.probes.front().at_s;
      probe = DescribeProbe(exp.probes.front());
      sc.probe = with_probe ? "brake" : "none";
      if (!with_probe) exp.probes.clear();
      exps.push_back(std::move(exp));
      out.push_back(std::move(sc));
    }
  }
  for (size_t i = 0; i < exps.size(); ++i) {
    out[i].summary = RunInMemory(exps[i], command_line);
    std::cout << "ran " << out[i].name << " with probe " << out[i].probe << "\n";
  }
  return out;
}

}  // namespace accattack::cli
