#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (unit + SUMO integration).
# Usage: tools/run-tests.sh [ctest args]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/install-deps.sh"
"$root/tools/build.sh"
ctest --test-dir "$root/build" -j"${JOBS:-2}" --output-on-failure "$@"
