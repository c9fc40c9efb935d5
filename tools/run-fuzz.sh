#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) in build-fuzz/ with Clang, ASan and UBSan, and runs
# each for SECONDS (default 20): the experiment loader, the attack loader and the expression
# compiler/evaluator. Exits non-zero on any finding (crash, sanitizer report, uncaught or
# unexpected exception, std::bad_alloc, RSS > 2 GB, an input taking > 5 s).
# Usage: tools/run-fuzz.sh [SECONDS]
#
# Corpus: generated at each run in build-fuzz/corpus/<target>/ from scenarios/ (attack files,
# the paper experiments with their paths made absolute via @PAPER@, every expression written in
# them), tests/fuzz/seeds/ and tests/fuzz/regressions/; new interesting inputs found by libFuzzer
# stay there for the next local run. Findings go to build-fuzz/findings/<target>/: minimize one
# with build-fuzz/fuzz/fuzz_<target> -minimize_crash=1 <file>, fix it, and save it in
# tests/fuzz/regressions/<target>/ (replayed by the unit test fuzz_regression_tests).
set -euo pipefail
seconds="${1:-20}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
cc="${CC:-clang}"
cxx="${CXX:-clang++}"
command -v "$cxx" >/dev/null || { echo "run-fuzz.sh: $cxx not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }

mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$cc" \
      -DCMAKE_CXX_COMPILER="$cxx" -DACC_ATTACK_FUZZ=ON > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j"${JOBS:-2}" --target fuzz_experiment fuzz_attacks fuzz_expression

# Seed corpora from scenarios/.
corpus="$build/corpus"
mkdir -p "$corpus/experiment" "$corpus/attacks" "$corpus/expression"
for f in "$root"/scenarios/*/attacks/*.xml "$root"/scenarios/*/*.xml; do
  [ -f "$f" ] || continue
  if grep -q '<attacks' "$f" && ! grep -q '<experiment' "$f"; then
    cp "$f" "$corpus/attacks/$(basename "$(dirname "$f")")-$(basename "$f")"
  fi
done
for f in "$root"/scenarios/paper/*.xml; do
  grep -q '<experiment' "$f" || continue
  sed -E 's#(config|file)="([^/"][^"]*)"#\1="@PAPER@/\2"#g' "$f" > "$corpus/experiment/paper-$(basename "$f")"
done
grep -ohE '(spacing|relativeSpeed|speed)="[^"]*"' "$root"/scenarios/*/*.xml "$root"/scenarios/*/attacks/*.xml 2>/dev/null |
  sort -u | while IFS= read -r attr; do
    name="${attr%%=*}"; text="${attr#*=\"}"; text="${text%\"}"
    case "$name" in spacing) var=s ;; relativeSpeed) var=dv ;; *) var=t ;; esac
    printf '%s:%s' "$var" "$text" > "$corpus/expression/$(printf '%s:%s' "$var" "$text" | md5sum | cut -c1-16)"
  done

status=0
for target in experiment attacks expression; do
  findings="$build/findings/$target"
  mkdir -p "$findings"
  log="$build/fuzz-$target.log"
  echo "== fuzz_$target for ${seconds}s (log: $log)"
  # detect_leaks: a leak is a finding too (lsan.supp covers uninstrumented third-party code).
  if ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" \
     LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp" \
     UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
     "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
       -max_len=8192 -print_final_stats=1 -dict="$root/tests/fuzz/dict.txt" \
       -artifact_prefix="$findings/" \
       "$corpus/$target" "$root/tests/fuzz/seeds/$target" "$root/tests/fuzz/regressions/$target" \
       > "$log" 2>&1; then
    grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' "$log" || tail -3 "$log"
  else
    status=1
    echo "FINDING in fuzz_$target:" >&2
    grep -E 'ERROR|runtime error|==ABORTING|Test unit written|deadly signal|timeout|out-of-memory|terminate' "$log" | head -20 >&2 || tail -40 "$log" >&2
  fi
done
[ "$status" = 0 ] && echo "run-fuzz.sh: no findings" || echo "run-fuzz.sh: findings in $build/findings" >&2
exit "$status"
