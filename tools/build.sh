#!/usr/bin/env bash
# Configures and builds acc-attack in build/ (Release). Usage: tools/build.sh [extra cmake args]
# BUILD_TARGETS="t1 t2" builds only those targets (default: all, the test suite included).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@" > "$root/build.log" 2>&1 \
  || { cat "$root/build.log"; exit 1; }
targets=()
if [ -n "${BUILD_TARGETS:-}" ]; then
  read -ra names <<< "$BUILD_TARGETS"
  targets=(--target "${names[@]}")
fi
cmake --build "$root/build" -j"${JOBS:-2}" "${targets[@]}"
