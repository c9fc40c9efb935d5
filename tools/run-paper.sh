#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reproduces the paper's Section 4
# experiment (baseline and Cases 1-6) headless on embedded SUMO: run folders, figures and
# report.md in results/paper/ (or OUT_DIR), then prints the comparison table.
# Usage: tools/run-paper.sh [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results/paper}"
"$root/tools/install-deps.sh"
# Only what it runs: the CLI and the SUMO module it loads (not the test suite).
BUILD_TARGETS="acc-attack accattack_sumo" "$root/tools/build.sh"
"$root/build/acc-attack" reproduce "$root/scenarios/paper" --out "$out"
"$root/build/acc-attack" table "$out"/baseline "$out"/case{1,2,3,4,5,6}
