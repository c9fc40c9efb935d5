#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace accattack {

// The rules for an output folder (--out, Python's out=; docs/failures.md "The --out folder").
// acc-attack replaces, or writes into, only a folder it made itself: every output folder it
// creates holds the marker file `.acc-attack` ({"tool": "acc-attack", "kind": ..., "version":
// ...}). Anything else at --out is refused before anything runs.

// The kinds of output folder. A command writes only into a folder of its own kind.
enum class OutKind {
  kRun,       // acc-attack run (and every run folder a sweep, optimize or reproduce writes)
  kSweep,     // acc-attack sweep
  kDataset,   // acc-attack dataset
  kReport,    // acc-attack reproduce
  kOptimize,  // acc-attack optimize
  kRoc,       // acc-attack roc (and plot's roc_<sweep>/)
  kFigures,   // acc-attack plot (and reproduce's figures/)
  kSynthesize,  // acc-attack synthesize
};

inline constexpr const char* kOutMarkerFile = ".acc-attack";

// "run", "sweep", "dataset", "report", "optimize", "roc", "figures", "synthesize".
const char* ToString(OutKind kind);

struct OutDirRules {
  // The files the command reads (experiment, attacks, SUMO config, study): --out may never be
  // one of them or a folder holding one.
  std::vector<std::filesystem::path> inputs;
  // --force: --out may be (or hold) the current folder. Nothing else is ever overridden.
  bool force = false;
};

// Checks an output path before anything runs and returns the folder to write: `out` itself,
// or, when `out` is a symlink, the folder it points to (a symlink is followed, never replaced).
// Throws InvalidInput, saying what is there, when `out` is empty or longer than PATH_MAX; is
// anything but a folder or a path that does not exist yet (a regular file, a dangling
// symlink, ...); is a folder with content that acc-attack did not make, or made as another
// kind; is `/`, the home folder or a folder holding it; is or holds one of rules.inputs; or,
// without rules.force, is or holds the current folder. An empty folder is fine.
std::filesystem::path CheckOutDir(const std::filesystem::path& out, OutKind kind,
                                  const OutDirRules& rules = {});

struct Experiment;
// The files of an experiment that --out must not hold: the experiment, its attack file, the SUMO
// config and additional files.
std::vector<std::filesystem::path> ExperimentInputs(const Experiment& exp);

// Writes the marker into the existing folder `dir` (atomically).
void WriteOutMarker(const std::filesystem::path& dir, OutKind kind);

// CheckOutDir, then creates the folder (with its parents) and its marker; returns the folder.
std::filesystem::path MakeOutDir(const std::filesystem::path& out, OutKind kind,
                                 const OutDirRules& rules = {});

// The kind of acc-attack folder `dir` is: from its marker or, for a folder an earlier version
// wrote (no marker), from the files it holds (see docs/failures.md); nullopt otherwise. Throws
// InvalidInput for a marker that is not one.
std::optional<OutKind> OutKindOf(const std::filesystem::path& dir);

}  // namespace accattack
