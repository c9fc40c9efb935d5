#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/experiment.h"
#include "report/report.h"

namespace accattack::cli {

// One run of `exp` on embedded SUMO kept in memory (no folder, no trajectories): its summary.
nlohmann::ordered_json RunInMemory(const Experiment& exp, const std::string& command_line);

// `reproduce`'s mitigation section (issue 22): every case of `cases` (attack files) run with
// `experiment` (a scenario's experiment_mitigate.xml) once without its <mitigation> and once
// with each of the four actions (the parameters its children declare), on embedded SUMO, kept
// in memory. Prints a line per run on stdout.
std::vector<MitigationCase> RunMitigationCases(const std::filesystem::path& experiment,
                                               const std::vector<std::filesystem::path>& cases,
                                               const std::string& command_line);

}  // namespace accattack::cli
