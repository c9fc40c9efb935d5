#!/usr/bin/env bash
# Builds acc-attack and its tests in build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DACC_ATTACK_SANITIZE=ON, RelWithDebInfo) and runs the test suite under them with ctest.
# Any sanitizer report fails the test that triggered it (halt_on_error, exit code).
# Usage: tools/run-sanitizers.sh [ctest args, e.g. -L unit]
#
# Third-party code (libsumo, muParser, ...) is not instrumented; leak reports from inside it are
# suppressed by tests/sanitizers/lsan.supp (each entry explained there), never the project's own.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-asan"
start=$(date +%s)
mkdir -p "$build"
# The Python module is left out: an uninstrumented /usr/bin/python3 cannot load an ASan module.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DACC_ATTACK_SANITIZE=ON \
      -DACC_ATTACK_WITH_PYTHON=OFF "${launcher[@]}" \
      > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
# Child processes (the CLI run by the integration tests, sumo for TraCI) inherit these, and so
# does the build: its gtest discovery runs each instrumented test binary (--gtest_list_tests),
# where a third-party library's load-time allocation (lsan.supp: CLN) must be suppressed too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake --build "$build" -j"${JOBS:-2}"
built=$(date +%s)

# The MPI tests' leak reports come from Open MPI components dlclose'd at exit: full (slow)
# unwinding gives them stacks that lsan.supp's Open MPI entries match. Everything else runs with
# the fast unwinder.
mpi_test='^Sweep\.(TwoMpiRanksEqualJobsOne|MpiInterruptedByCtrlCResumesWithTheRest)$'
status=0
ctest --test-dir "$build" -j"${JOBS:-2}" --output-on-failure --timeout 600 -E "$mpi_test" "$@" || status=1
LSAN_OPTIONS="$LSAN_OPTIONS:fast_unwind_on_malloc=0" \
  ctest --test-dir "$build" --output-on-failure --timeout 600 -R "$mpi_test" "$@" || status=1
done_at=$(date +%s)
echo "run-sanitizers.sh: build $((built - start)) s, tests $((done_at - built)) s"
exit "$status"
