#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's Section 4 experiment
# (baseline and Cases 1-6) headless on embedded SUMO. Results in results/paper/<case>/.
# Usage: tools/run-paper.sh [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results/paper}"
"$root/tools/install-deps.sh"
"$root/tools/build.sh"
mkdir -p "$out"
for c in baseline case1 case2 case3 case4 case5 case6; do
  "$root/build/acc-attack" run "$root/scenarios/paper/experiment.xml" \
    --attacks "$root/scenarios/paper/attacks/$c.xml" --out "$out/$c" > /dev/null
done
"$root/build/acc-attack" table "$out"/baseline "$out"/case{1,2,3,4,5,6}
