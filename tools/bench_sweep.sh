#!/usr/bin/env bash
# Sweep scaling benchmark (issue 24): one study swept with --jobs 1 and with --jobs N (default 2)
# by the same binary on the same machine, and the speed-up (wall time of --jobs 1 / --jobs N).
#   jobs1       acc-attack sweep STUDY --out ... --jobs 1
#   jobsN       acc-attack sweep STUDY --out ... --jobs N
#   mpi         mpirun -np N acc-attack sweep STUDY --out ... (with --mpi; needs an MPI build)
#   ceiling     N independent --jobs 1 sweeps of the study started together ("parallel")
#               against the same N one after the other ("serial"): what the machine itself gives
#               N independent processes of this work (shared caches, memory bandwidth, the
#               hypervisor), with nothing shared between them; the ceiling of the speed-up
# Repetitions are paired: each repetition runs every variant once, in turn, the order of jobs1
# and jobsN swapped every other repetition. The speed-up is reported as the median over the
# repetitions of the paired ratio jobs1 / jobsN, beside the ratio of the medians. Every sweep's
# results.csv and study-grid.txt must be the same files as the first one's, or the script fails
# (the records in runs.d/ hold their wall times, so they differ). "run_s" is the sum over the runs of the time each worker spent in its run (runs.d/*.json
# "seconds"): the wall time of --jobs 1 minus it is the sweep's own cost (the parent, forks,
# records, results.csv).
#
# Usage: tools/bench_sweep.sh [STUDY=scenarios/paper/study_sumo.xml] [REPEATS=5] [JOBS=2]
#        tools/bench_sweep.sh --mpi [STUDY] [REPEATS] [JOBS]
# Needs acc-attack: ACC_ATTACK=/path/to/acc-attack (default: build/acc-attack of this repo).
# BENCH_KEEP=1 keeps the temporary folder (the sweeps' outputs and logs). On a shared machine run
# it under the build lock, so no build runs beside it: flock /tmp/acc-build.lock tools/bench_sweep.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mpi=0
if [ "${1:-}" = "--mpi" ]; then mpi=1; shift; fi
study="$(realpath "${1:-$root/scenarios/paper/study_sumo.xml}")"
repeats="${2:-5}"
jobs="${3:-2}"
bin="${ACC_ATTACK:-${ACC_ATTACK_BIN:-$root/build/acc-attack}}"
[ -x "$bin" ] || { echo "bench_sweep: $bin not found (build acc-attack, or set ACC_ATTACK)" >&2; exit 1; }
[ -f "$study" ] || { echo "bench_sweep: $study not found" >&2; exit 1; }
if [ "$mpi" = 1 ]; then
  command -v mpirun > /dev/null || { echo "bench_sweep: mpirun not in PATH" >&2; exit 1; }
  "$bin" sweep --help | grep -q "this build has no MPI" &&
    { echo "bench_sweep: $bin is built without MPI" >&2; exit 1; }
fi
tmp="$(mktemp -d)"
trap 'if [ -n "${BENCH_KEEP:-}" ]; then echo "bench_sweep: kept $tmp" >&2; else rm -rf "$tmp"; fi' EXIT
mkdir -p "$tmp/time" "$tmp/out"
root_opt=(); [ "$(id -u)" = 0 ] && root_opt=(--allow-run-as-root)  # Open MPI refuses root otherwise

now() { date +%s.%N; }
elapsed() { awk -v a="$2" -v b="$1" 'BEGIN { printf "%.3f\n", a - b }'; }
sweep_cmd() {  # sweep_cmd VARIANT OUT: the command line in cmd
  case "$1" in
    jobs1) cmd=("$bin" sweep "$study" --out "$2" --jobs 1 --no-progress) ;;
    jobsN) cmd=("$bin" sweep "$study" --out "$2" --jobs "$jobs" --no-progress) ;;
    mpi)   cmd=(mpirun --oversubscribe ${root_opt[@]+"${root_opt[@]}"} -np "$jobs" "$bin" sweep "$study" --out "$2" --jobs 1 --no-progress) ;;
  esac
}
run_sweep() {  # run_sweep VARIANT REPETITION: appends the wall time to $tmp/time/VARIANT.wall
  local v="$1" r="$2" out="$tmp/out/$1.$2" t0 t1
  sweep_cmd "$v" "$out"
  t0=$(now)
  if ! "${cmd[@]}" > "$tmp/time/$v.$r.log" 2>&1; then
    tail -n 20 "$tmp/time/$v.$r.log" >&2; echo "bench_sweep: $v failed: ${cmd[*]}" >&2; exit 1
  fi
  t1=$(now)
  elapsed "$t0" "$t1" >> "$tmp/time/$v.wall"
  python3 -c 'import glob, json, sys
print("%.3f" % sum(json.load(open(f))["seconds"] for f in glob.glob(sys.argv[1] + "/runs.d/*.json")))' \
    "$out" >> "$tmp/time/$v.run"
  grep -q ', 0 failed$' "$tmp/time/$v.$r.log" ||
    { cat "$tmp/time/$v.$r.log" >&2; echo "bench_sweep: $v: failed runs" >&2; exit 1; }
}
run_ceiling() {  # run_ceiling REPETITION: N --jobs 1 sweeps one after the other, then N at once
  local r="$1" t0 t1 i pids=()
  t0=$(now)
  for i in $(seq "$jobs"); do sweep_cmd jobs1 "$tmp/out/ceil.$r.s$i"; "${cmd[@]}" > /dev/null; done
  t1=$(now)
  elapsed "$t0" "$t1" >> "$tmp/time/serial.wall"
  t0=$(now)
  for i in $(seq "$jobs"); do sweep_cmd jobs1 "$tmp/out/ceil.$r.p$i"; "${cmd[@]}" > /dev/null & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p"; done
  t1=$(now)
  elapsed "$t0" "$t1" >> "$tmp/time/parallel.wall"
  rm -rf "$tmp/out/ceil.$r".*
}
median() { sort -g "$1" | awk '{ x[NR] = $1 } END { print (NR % 2 ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2) }'; }

variants=(jobs1 jobsN)
[ "$mpi" = 1 ] && variants+=(mpi)
echo "$(basename "$study"): --jobs 1 against --jobs $jobs$([ "$mpi" = 1 ] && echo " and mpirun -np $jobs"), $repeats paired repetitions" >&2
echo "acc-attack: $bin" >&2
for r in $(seq "$repeats"); do
  order=("${variants[@]}")
  [ $((r % 2)) = 0 ] && order=(jobsN jobs1 "${variants[@]:2}")
  for v in "${order[@]}"; do run_sweep "$v" "$r"; done
  run_ceiling "$r"
  # Every sweep's outputs are the same files as the first one's.
  for v in "${variants[@]}"; do
    for f in results.csv study-grid.txt; do
      cmp -s "$tmp/out/jobs1.1/$f" "$tmp/out/$v.$r/$f" ||
        { echo "bench_sweep: $v repetition $r: $f differs from jobs1's" >&2; exit 1; }
    done
  done
  [ -n "${BENCH_KEEP:-}" ] || for v in "${variants[@]}"; do [ "$r" = 1 ] && [ "$v" = jobs1 ] || rm -rf "$tmp/out/$v.$r"; done
  echo "  repetition $r done" >&2
done

label() { case "$1" in jobsN) echo "jobs$jobs" ;; mpi) echo "mpi-np$jobs" ;; *) echo "$1" ;; esac; }
printf '%-14s %9s %9s %9s %11s\n' variant median_s min_s max_s run_s_median
for v in "${variants[@]}" serial parallel; do
  rs="-"; [ -f "$tmp/time/$v.run" ] && rs="$(median "$tmp/time/$v.run")"
  printf '%-14s %9.2f %9.2f %9.2f %11s\n' "$(label "$v")" "$(median "$tmp/time/$v.wall")" \
    "$(sort -g "$tmp/time/$v.wall" | head -n 1)" "$(sort -g "$tmp/time/$v.wall" | tail -n 1)" "$rs"
done
paired() {  # paired A B: the median over the repetitions of A / B, and the ratio of the medians
  paste "$tmp/time/$1.wall" "$tmp/time/$2.wall" | awk '{ printf "%.4f\n", $1 / $2 }' > "$tmp/time/$1-$2.ratio"
  printf '%-34s %6.2f   (ratio of medians %.2f)\n' "speed-up $(label "$2") (paired median)" \
    "$(median "$tmp/time/$1-$2.ratio")" "$(awk -v a="$(median "$tmp/time/$1.wall")" -v b="$(median "$tmp/time/$2.wall")" 'BEGIN { print a / b }')"
}
for v in "${variants[@]:1}"; do paired jobs1 "$v"; done
paste "$tmp/time/serial.wall" "$tmp/time/parallel.wall" | awk '{ printf "%.4f\n", $1 / $2 }' > "$tmp/time/ceiling.ratio"
printf '%-34s %6.2f\n' "ceiling: $jobs sweeps at once (paired)" "$(median "$tmp/time/ceiling.ratio")"
