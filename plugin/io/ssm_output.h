#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace accattack {

// One extreme of a conflict in SUMO's SSM output (<minTTC>, <maxDRAC>, <PET>).
struct SsmExtreme {
  double time = 0.0;   // [s]
  double value = 0.0;  // [s] or [m/s^2]
  int type = -1;       // SUMO's encounter type code (2: ego follows foe, 3: foe follows ego)
};

// One <conflict> of SUMO's SSM device output (docs/metrics.md#sumos-ssm-device): an encounter
// of the equipped vehicle `ego` with `foe` in which a measure crossed its threshold. A measure
// SUMO reports as "NA" (never defined in the encounter) is absent.
struct SsmConflict {
  std::string ego;
  std::string foe;
  double begin = 0.0;  // [s]
  double end = 0.0;    // [s]
  std::optional<SsmExtreme> min_ttc;
  std::optional<SsmExtreme> max_drac;
  std::optional<SsmExtreme> pet;
  std::string where;  // file:line
};

// Reads SUMO's SSM output tolerantly (SUMO's file: any root, unknown elements and attributes
// ignored, .gz inflated): every <conflict> child of the root, in file order. Throws
// InvalidInput "<file>:<line>: ..." for a file that cannot be read, malformed XML, a conflict
// without ego or foe, or a number that is neither a number nor "NA".
std::vector<SsmConflict> ReadSsmOutput(const std::filesystem::path& file);

}  // namespace accattack
