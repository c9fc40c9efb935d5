#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report/report.h"

namespace accattack::cli {

// `reproduce`'s safety section (issue 31): every case of `cases` (attack files) run with
// `experiment` (a scenario's experiment_brake.xml: detectors, <safety> and one <probe>) once
// without its <probe> and once with it, on embedded SUMO, kept in memory; `probe` gets a
// description of the probe. Throws InvalidInput (before any run) if the experiment has no
// <safety> or not exactly one <probe>. Prints a line per run on stdout.
std::vector<SafetyCase> RunSafetyCases(const std::filesystem::path& experiment,
                                       const std::vector<std::filesystem::path>& cases,
                                       const std::string& command_line, std::string& probe);

}  // namespace accattack::cli
