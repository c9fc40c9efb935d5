#!/usr/bin/env bash
# Cost of the platoon controllers (issue 32, docs/benchmarks.md "Platoon controllers"):
#  1. a platoon step per vehicle-step for each controller of scenarios/platoon/sine/
#     (experiment_*.xml: 7 followers behind the sinusoidal leader, embedded SUMO, no
#     trajectory log; PLATOONS such platoons on the road at once, 750 m apart, for a larger
#     signal), by difference: each controller run to END_LONG and to END_SHORT, the difference
#     of the wall times divided by the 7 x PLATOONS followers x (END_LONG - END_SHORT) / 0.1
#     steps, so that process start, SUMO's load and the first steps cancel. Ratios against CACC's
#     step (SUMO's CACC: one beacon link each; PATH and Flatbed read two, PlexeACC none).
#  2. the freeway benchmark (tools/bench_network.sh's acc-attack run: scenarios/freeway,
#     attacks/baseline.xml, --trajectories none, 900 s) with its 20 % OVRV (experiment.xml)
#     against the same 20 % as SUMO's CACC (experiment_cacc.xml), and the CACC run under the
#     jamming campaign attacks/jam_campaign.xml.
# Repetitions are paired (each repetition runs every variant once, in turn); medians and ratios of
# medians are printed. Run it under the build lock so that nothing else of yours runs meanwhile:
#   flock /tmp/acc-build.lock tools/bench_platoon.sh 5 3
#
# Usage: tools/bench_platoon.sh [PLATOON_REPEATS=5] [FREEWAY_REPEATS=3] [END_SHORT=20] [END_LONG=190] [PLATOONS=3]
# Needs acc-attack: ACC_ATTACK=/path/to/acc-attack (default: build/acc-attack of this repo).
# BENCH_KEEP=1 keeps the temporary folder. FREEWAY_REPEATS=0 skips the freeway part.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prep="${1:-5}"
frep="${2:-3}"
end_short="${3:-20}"
end_long="${4:-190}"
platoons="${5:-3}"
bin="${ACC_ATTACK:-$root/build/acc-attack}"
[ -x "$bin" ] || { echo "bench_platoon: $bin not found (build acc-attack, or set ACC_ATTACK)" >&2; exit 1; }
sine="$root/scenarios/platoon/sine"
fw="$root/scenarios/freeway"
tmp="$(mktemp -d)"
trap 'if [ -n "${BENCH_KEEP:-}" ]; then echo "bench_platoon: kept $tmp" >&2; else rm -rf "$tmp"; fi' EXIT
mkdir -p "$tmp/time" "$tmp/out"
now() { date +%s.%N; }
median() { sort -g "$1" | awk '{ x[NR] = $1 } END { print (NR % 2 ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2) }'; }
timed() {  # timed NAME ARGS...: runs acc-attack ARGS, appends the wall time to $tmp/time/NAME
  local name="$1" t0 t1
  shift
  t0=$(now)
  if ! "$bin" "$@" > "$tmp/time/$name.log" 2>&1; then
    tail -n 20 "$tmp/time/$name.log" >&2; echo "bench_platoon: $name failed" >&2; exit 1
  fi
  t1=$(now)
  awk -v a="$t1" -v b="$t0" 'BEGIN { printf "%.4f\n", a - b }' >> "$tmp/time/$name"
}

# 1. The platoon step per controller.
laws=()
for f in "$sine"/experiment_*.xml; do
  law="$(basename "$f" .xml | sed 's/^experiment_//')"
  laws+=("$law")
  # PLATOONS copies of the law's platoon on the road (leaders 750 m apart, so that no radar of
  # 250 m sees the platoon ahead and each keeps its own platoon leader), the experiment naming
  # them, without <metrics> (its window ends after END_SHORT), the scenario's paths absolute.
  python3 - "$sine/$law.rou.xml" "$tmp/$law.rou.xml" "$platoons" <<'PY'
import re, sys
src, out, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
text = open(src).read()
veh = re.findall(r'    <vehicle id="p(\d)" (.*?)departPos="([0-9.]+)"(.*)/>', text)
head = text[:text.index('    <vehicle ')]
lines = [head.rstrip()]
for j in range(k):
    for i, a, pos, b in veh:
        lines.append('    <vehicle id="k%dp%s" %sdepartPos="%.3f"%s/>' % (j, i, a, float(pos) + 400 - 750 * j, b))
open(out, 'w').write('\n'.join(lines) + '\n</routes>\n')
PY
  followers="$(for j in $(seq 0 $((platoons - 1))); do for i in 1 2 3 4 5 6 7; do printf 'k%dp%d ' "$j" "$i"; done; done)"
  leaders="$(for j in $(seq 0 $((platoons - 1))); do printf 'k%dp0 ' "$j"; done)"
  sed -e "s|config=\"sine.sumocfg\"|config=\"$sine/sine.sumocfg\"|" \
      -e "s|additional=\"$law.rou.xml\"|additional=\"$tmp/$law.rou.xml\"|" \
      -e "s|<acc vehicles=\"p1 p2 p3 p4 p5 p6 p7\"|<acc vehicles=\"${followers% }\"|" \
      -e "s|<profile vehicles=\"p0\"|<profile vehicles=\"${leaders% }\"|" \
      -e '/<metrics /d' "$f" > "$tmp/$law.xml"
  grep -q "<metrics \|\"p0\"\|\"p1 " "$tmp/$law.xml" && { echo "bench_platoon: could not rewrite $f" >&2; exit 1; }
done
steps=$(awk -v a="$end_long" -v b="$end_short" -v k="$platoons" 'BEGIN { print 7 * k * (a - b) / 0.1 }')
echo "platoon: ${laws[*]}; ends $end_short s and $end_long s ($steps follower-steps apart), $prep paired repetitions" >&2
for law in "${laws[@]}"; do  # one untimed run each first: SUMO's files and the binary in the cache
  "$bin" run "$tmp/$law.xml" --trajectories none --end "$end_short" --out "$tmp/out/p" > /dev/null 2>&1
done
for r in $(seq "$prep"); do
  for law in "${laws[@]}"; do
    for end in "$end_short" "$end_long"; do
      timed "$law.$end" run "$tmp/$law.xml" --trajectories none --end "$end" --out "$tmp/out/p"
    done
    # the per-repetition difference, so that each repetition is paired
    paste "$tmp/time/$law.$end_long" "$tmp/time/$law.$end_short" | tail -n 1 |
      awk -v n="$steps" '{ printf "%.4f\n", ($1 - $2) / n * 1e6 }' >> "$tmp/time/$law.us"
  done
  echo "  platoon repetition $r done" >&2
done
printf '%-10s %14s %14s %14s %10s\n' controller us_per_vstep min_us max_us /CACC
cacc=$(median "$tmp/time/cacc.us")
for law in "${laws[@]}"; do
  m=$(median "$tmp/time/$law.us")
  printf '%-10s %14.3f %14.3f %14.3f %10.3f\n' "$law" "$m" "$(sort -g "$tmp/time/$law.us" | head -n 1)" \
    "$(sort -g "$tmp/time/$law.us" | tail -n 1)" "$(awk -v a="$m" -v b="$cacc" 'BEGIN { print a / b }')"
done
[ "$frep" -gt 0 ] || exit 0

# 2. The freeway: 20 % OVRV, 20 % CACC, 20 % CACC under the jamming campaign.
absolute() {  # absolute IN OUT: IN with config="..." and file="..." made absolute
  sed -e "s|config=\"freeway.sumocfg\"|config=\"$fw/freeway.sumocfg\"|" \
      -e "s|file=\"attacks/|file=\"$fw/attacks/|" "$1" > "$2"
}
absolute "$fw/experiment.xml" "$tmp/ovrv.xml"
absolute "$fw/experiment_cacc.xml" "$tmp/cacc.xml"
echo "freeway: 900 s, $frep paired repetitions" >&2
for r in $(seq "$frep"); do
  timed fw-ovrv run "$tmp/ovrv.xml" --attacks "$fw/attacks/baseline.xml" --trajectories none --out "$tmp/out/fw-ovrv"
  timed fw-cacc run "$tmp/cacc.xml" --attacks "$fw/attacks/baseline.xml" --trajectories none --out "$tmp/out/fw-cacc"
  timed fw-cacc-jam run "$tmp/cacc.xml" --attacks "$fw/attacks/jam_campaign.xml" --trajectories none --out "$tmp/out/fw-cacc-jam"
  echo "  freeway repetition $r done" >&2
done
printf '%-12s %9s %9s %9s %8s\n' variant median_s min_s max_s /ovrv
ovrv=$(median "$tmp/time/fw-ovrv")
for v in fw-ovrv fw-cacc fw-cacc-jam; do
  m=$(median "$tmp/time/$v")
  printf '%-12s %9.2f %9.2f %9.2f %8.3f\n' "$v" "$m" "$(sort -g "$tmp/time/$v" | head -n 1)" \
    "$(sort -g "$tmp/time/$v" | tail -n 1)" "$(awk -v a="$m" -v b="$ovrv" 'BEGIN { print a / b }')"
done
for v in fw-ovrv fw-cacc fw-cacc-jam; do
  python3 -c 'import json, sys
s = json.load(open(sys.argv[1])); n = s["network"]
att = sum(a.get("attacked_steps", 0) for a in s["acc_vehicles"].values())
jam = sum(1 for a in s["acc_vehicles"].values() if a.get("attacked_steps", 0) > 0)
print("%-12s departed %d arrived %d acc %d (attacked %d, %d steps) throughput %.0f veh/h speed %.2f m/s "
      "time_loss %.1f s fuel %.2f L/100km hard_braking_steps %d collisions %d interventions %d" % (
    sys.argv[2], n["vehicles_departed"], n["vehicles_arrived"], len(s["acc_vehicles"]), jam, att,
    n["throughput_vph"], n["speed_mean_mps"], n["mean_time_loss_s"] or 0, n["fuel_l_per_100km"],
    n["hard_braking_steps"], n["collisions"], n["supervisor_interventions"]))' "$tmp/out/$v/summary.json" "$v"
done
