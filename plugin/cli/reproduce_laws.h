#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report/report.h"

namespace accattack::cli {

// `reproduce`'s per-law section (issue 23): every case of `cases` (attack files) with the
// scenario's experiment.xml and each experiment_law_*.xml in `scenario` (in name order), on
// embedded SUMO, kept in memory, each case also judged by `check` under that law. Everything
// is loaded before the first run. Empty when the scenario has no experiment_law_*.xml. Prints a
// line per run on stdout.
std::vector<LawCase> RunLawCases(const std::filesystem::path& scenario,
                                 const std::vector<std::filesystem::path>& cases,
                                 const std::string& command_line);

}  // namespace accattack::cli
