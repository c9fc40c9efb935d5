#!/usr/bin/env bash
# Builds and runs bench_ode: the paper's Case 3 (10 vehicles, 200 s) per ODE integrator, in
# memory and as a full run with output files, and on embedded SUMO for comparison.
# Usage: tools/bench_ode.sh [build dir (default build-bench)] [Google Benchmark flags]
#   e.g. tools/bench_ode.sh build-bench --benchmark_repetitions=5 --benchmark_min_time=1
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build-bench}"
[[ $# -gt 0 ]] && shift
[[ "$build" = /* ]] || build="$root/$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
if grep -q "Google Benchmark not found" "$build.configure.log"; then
  echo "bench_ode is not built: Google Benchmark was not found (Debian: libbenchmark-dev)" >&2
  exit 1
fi
cmake --build "$build" -j"${JOBS:-2}" --target bench_ode
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bench_ode" --benchmark_counters_tabular=true "$@"
