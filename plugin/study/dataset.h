#pragma once

#include <filesystem>
#include <string>

#include "study/study.h"

namespace accattack {

struct DatasetOptions {
  bool gzip = false;            // samples.csv.gz instead of samples.csv
  double test_fraction = 0.25;  // share of runs in the test split, in (0, 1)
  long split_seed = 0;          // the split's draw (seeded by run index)
};

struct DatasetReport {
  long runs = 0;      // runs of the study with a trajectory
  long samples = 0;   // rows written (ACC vehicles' samples)
  long attacked = 0;  // of those with label 1
  long test_runs = 0;
  std::filesystem::path samples_file, manifest_file;
};

// Collects the labelled samples of the ACC vehicles of a finished sweep with kept runs
// (`sweep_dir`/runs/<run>/trajectories.csv and summary.json) into `sweep_dir`/samples.csv[.gz]
// and `sweep_dir`/manifest.json (columns with units; every run's parameters, seeds, attack
// file, attack ids, types and set-C verdicts; the train/test split, by run). Throws
// InvalidInput when a run folder is missing. Both files are written atomically; the samples file
// of the other --gzip setting, left by an earlier dataset in the folder, is removed.
DatasetReport WriteDataset(const Study& study, const std::filesystem::path& sweep_dir,
                           const DatasetOptions& opt);

}  // namespace accattack
