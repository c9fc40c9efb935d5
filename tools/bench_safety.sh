#!/usr/bin/env bash
# Cost of the safety measures (issue 31) on the freeway benchmark: acc-attack's run of
# tools/bench_network.sh (scenarios/freeway/experiment.xml, 20 % OVRV ACC, supervisor="sumo",
# attacks/baseline.xml, --trajectories none, embedded SUMO), in these variants:
#   none          experiment.xml: no <safety>
#   safety        experiment_safety.xml: <safety ... ssm="false">, acc-attack's own measures only
#   safety-ssm    the same with ssm="true": also SUMO's SSM device, which a share rule puts on
#                 every vehicle (--device.ssm.probability 1)
#   safety-ssm-acc  the same vehicles named by id (<acc vehicles="..."> listing the ACC vehicles
#                 of the "safety" run, so the run is the same): the device on the ACC vehicles
#                 only (--device.ssm.explicit), what a share rule would cost if SUMO could be told
#                 the ids before they depart
# Repetitions are paired (each repetition runs every variant once, in turn); the medians, their
# ratios against "none" and peak RSS (/usr/bin/time -v) are printed. Run it under the build lock
# so that nothing else runs meanwhile: flock /tmp/acc-build.lock tools/bench_safety.sh 900 5
#
# Usage: tools/bench_safety.sh [END_S=900] [REPEATS=5]
# Needs acc-attack: ACC_ATTACK=/path/to/acc-attack (default: build/acc-attack of this repo).
# BENCH_KEEP=1 keeps the temporary folder (run folders, /usr/bin/time reports).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
end="${1:-900}"
repeats="${2:-5}"
bin="${ACC_ATTACK:-$root/build/acc-attack}"
[ -x "$bin" ] || { echo "bench_safety: $bin not found (build acc-attack, or set ACC_ATTACK)" >&2; exit 1; }
src="$root/scenarios/freeway"
tmp="$(mktemp -d)"
trap 'if [ -n "${BENCH_KEEP:-}" ]; then echo "bench_safety: kept $tmp" >&2; else rm -rf "$tmp"; fi' EXIT
mkdir -p "$tmp/time" "$tmp/out"

# The experiments, with the scenario's paths made absolute (they are read relative to the file).
absolute() {  # absolute IN OUT: IN with config="..." and file="..." made absolute
  sed -e "s|config=\"freeway.sumocfg\"|config=\"$src/freeway.sumocfg\"|" \
      -e "s|file=\"attacks/|file=\"$src/attacks/|" "$1" > "$2"
}
absolute "$src/experiment_safety.xml" "$tmp/safety.xml"
grep -q 'ssm="false"' "$tmp/safety.xml" || { echo "bench_safety: experiment_safety.xml is not ssm=\"false\"" >&2; exit 1; }
sed -e 's| ssm="false"| ssm="true"|' "$tmp/safety.xml" > "$tmp/safety-ssm.xml"
run_args=(--attacks "$src/attacks/baseline.xml" --trajectories none --end "$end")

# The ACC vehicles of one "safety" run, then the same experiment naming them by id.
"$bin" run "$tmp/safety.xml" "${run_args[@]}" --out "$tmp/out/ids" > /dev/null
ids="$(python3 -c 'import json, sys
print(" ".join(sorted(json.load(open(sys.argv[1]))["safety"]["vehicles"])))' "$tmp/out/ids/summary.json")"
sed -e "s|<acc share=\"0.2\" seed=\"7\" |<acc vehicles=\"$ids\" |" -e 's| ssm="false"| ssm="true"|' \
  "$tmp/safety.xml" > "$tmp/safety-ssm-acc.xml"
grep -q '<acc vehicles=' "$tmp/safety-ssm-acc.xml" || { echo "bench_safety: could not name the ACC vehicles" >&2; exit 1; }

variants=(none safety safety-ssm safety-ssm-acc)
exp_of() {
  case "$1" in
    none) echo "$src/experiment.xml" ;;
    *) echo "$tmp/$1.xml" ;;
  esac
}
now() { date +%s.%N; }
run_one() {  # run_one VARIANT REPETITION: appends the wall time to $tmp/time/VARIANT.wall
  local v="$1" r="$2" t0 t1
  rm -rf "$tmp/out/$v"
  t0=$(now)
  if ! /usr/bin/time -v -o "$tmp/time/$v.$r" "$bin" run "$(exp_of "$v")" "${run_args[@]}" \
       --out "$tmp/out/$v" > "$tmp/time/$v.$r.log" 2>&1; then
    tail -n 20 "$tmp/time/$v.$r.log" >&2; echo "bench_safety: $v failed" >&2; exit 1
  fi
  t1=$(now)
  awk -v a="$t1" -v b="$t0" 'BEGIN { printf "%.3f\n", a - b }' >> "$tmp/time/$v.wall"
}
median() { sort -g "$1" | awk '{ x[NR] = $1 } END { print (NR % 2 ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2) }'; }
peak() {  # peak VARIANT: the largest peak RSS over the repetitions [MB]
  local r f=()
  for r in $(seq "$repeats"); do f+=("$tmp/time/$1.$r"); done
  awk -F': ' '/Maximum resident set size/ { if ($2 > m) m = $2 } END { printf "%.0f", m / 1024 }' "${f[@]}"
}

echo "freeway, ${end} s simulated at 0.1 s, $repeats paired repetitions; acc-attack: $bin" >&2
for r in $(seq "$repeats"); do
  for v in "${variants[@]}"; do run_one "$v" "$r"; done
  echo "  repetition $r done" >&2
done
declare -A med
printf '%-16s %9s %9s %9s %12s %8s\n' variant median_s min_s max_s peak_RSS_MB /none
for v in "${variants[@]}"; do med[$v]=$(median "$tmp/time/$v.wall"); done
for v in "${variants[@]}"; do
  printf '%-16s %9.2f %9.2f %9.2f %12s %8.3f\n' "$v" "${med[$v]}" "$(sort -g "$tmp/time/$v.wall" | head -n 1)" \
    "$(sort -g "$tmp/time/$v.wall" | tail -n 1)" "$(peak "$v")" \
    "$(awk -v a="${med[$v]}" -v b="${med[none]}" 'BEGIN { print a / b }')"
done
for v in safety safety-ssm safety-ssm-acc; do
  python3 -c 'import json, sys
s = json.load(open(sys.argv[1])); n = s["safety"]["network"]
print("%-16s acc_vehicles %s of %s departed, min_ttc_s %s, tet_s %.1f, ssm_conflicts %s, file conflicts %s" % (
    sys.argv[2], n["acc_vehicles"], s["network"]["vehicles_departed"], n["min_ttc_s"], n["tet_s"],
    n["ssm_conflicts"], None if s["safety"]["ssm"] is None else len(s["safety"]["ssm"]["conflicts"])))' \
    "$tmp/out/$v/summary.json" "$v"
done
