#!/usr/bin/env bash
# Network benchmark (issue 12): the freeway scenario (3 lanes, 9 km, ~4,600 veh/h) at 20 % ACC
# penetration, run several ways on the same machine, and the ratios of their median wall times:
#   plain            sumo alone, the ACC share driven by SUMO's own ACC car-following model
#   minimal-libsumo  tools/bench/minimal_loop.cpp over libsumo (in-process): a hand-written OVRV
#                    controller that does nothing else (the floor of an external controller)
#   minimal-libsumo-all  the same loop that also reads every vehicle's speed and acceleration
#                    each step by getters (--read-all getters, the cheapest way measured in
#                    process): the equal-work floor, since acc-attack reads them for its network
#                    metrics
#   minimal-libsumo-all-subs  the same by subscribing every vehicle (--read-all subscriptions)
#   minimal-libtraci the ACC-only loop over libtraci (against a sumo process)
#   minimal-libtraci-all  the equal-work loop over libtraci, by subscriptions
#   acc-attack       acc-attack run (libsumo in-process, the default --read auto: getters)
#   acc-attack-subs  the same with --read subscriptions
#   acc-attack-traci acc-attack run --engine traci (libtraci against a sumo process, subscriptions)
# No attack (attacks/baseline.xml), no trajectory log (--trajectories none), step 0.1 s, the
# same SUMO seed, ACC share, ACC seed and vType as scenarios/freeway/experiment.xml (which must
# use supervisor="sumo", as the minimal loop's speed mode 25 does). The minimal loop selects the
# same vehicles as acc-attack (the same seeded hash of the vehicle id).
# Repetitions are paired: each repetition runs every variant once, in turn. Peak RSS is from
# /usr/bin/time -v; for the TraCI variants the sumo server's is measured too (through a "sumo"
# wrapper first in PATH) and shown after a "+".
#
# Usage: tools/bench_network.sh [END_S=900] [REPEATS=3]
#        tools/bench_network.sh --a10kw [END_S=1800] [REPEATS=3]
#   --a10kw: the A10KW motorway of sumo-tools (/usr/share/sumo/tools/game/A10KW.sumocfg, about
#   6,900 vehicles), the experiment of tools/a10kw_experiment.sh (20 % OVRV, supervisor="sumo")
#   against plain sumo of the installed config at step 0.1 s with SUMO's ACC model for the same
#   share, and the minimal loop over libsumo. SUMO's outputs (tlsstate.xml, netstate.xml of the
#   config's additional file) go to a temporary folder, never into the package folder.
# Needs acc-attack: ACC_ATTACK=/path/to/acc-attack (default: build/acc-attack of this repo).
# Builds tools/bench into build-bench/ of this repo (cmake, -j2). BENCH_KEEP=1 keeps the temporary
# folder (logs, /usr/bin/time reports, SUMO outputs).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode=freeway
if [ "${1:-}" = "--a10kw" ]; then mode=a10kw; shift; fi
if [ "$mode" = a10kw ]; then end="${1:-1800}"; else end="${1:-900}"; fi
repeats="${2:-3}"
bin="${ACC_ATTACK:-${ACC_ATTACK_BIN:-$root/build/acc-attack}}"
[ -x "$bin" ] || { echo "bench_network: $bin not found (build acc-attack, or set ACC_ATTACK)" >&2; exit 1; }
sumo_bin="$(command -v sumo)" || { echo "bench_network: sumo not in PATH" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'if [ -n "${BENCH_KEEP:-}" ]; then echo "bench_network: kept $tmp" >&2; else rm -rf "$tmp"; fi' EXIT

# The minimal loop, built on its own (tools/bench is not part of the main CMake project).
if ! { cmake -S "$root/tools/bench" -B "$root/build-bench" && cmake --build "$root/build-bench" -j2; } \
     > "$tmp/build.log" 2>&1; then
  cat "$tmp/build.log" >&2; echo "bench_network: building tools/bench failed" >&2; exit 1
fi
ml="$root/build-bench/minimal_loop"

# The sumo that libtraci starts (from PATH) runs under /usr/bin/time -v, to see its peak RSS.
mkdir -p "$tmp/wrap" "$tmp/time"
cat > "$tmp/wrap/sumo" <<EOF
#!/bin/sh
exec /usr/bin/time -v -o "\${BENCH_SERVER_TIME:-/dev/null}" "$sumo_bin" "\$@"
EOF
chmod +x "$tmp/wrap/sumo"
export PATH="$tmp/wrap:$PATH"

attr() {  # attr FILE ELEMENT ATTRIBUTE: the attribute of the first such element ("" if none)
  python3 -c 'import sys, xml.etree.ElementTree as T
e = T.parse(sys.argv[1]).getroot().find(".//" + sys.argv[2])
print("" if e is None else e.get(sys.argv[3], ""))' "$@"
}
# SUMO options every SUMO run gets (acc-attack passes the same to its own SUMO).
common=(--step-length 0.1 --collision.mingap-factor 0 --collision.action warn --no-step-log true
        --no-warnings true --verbose false --duration-log.disable true --xml-validation never)
# SUMO's ACC model with the physical parameters of acc-attack's ACC vType.
acc_sumo='carFollowModel="ACC" vClass="passenger" length="5" minGap="2" maxSpeed="30" accel="1.4" decel="2.5" emergencyDecel="4.5" speedFactor="1" speedDev="0"'

if [ "$mode" = freeway ]; then
  src="$root/scenarios/freeway"
  exp="$src/experiment.xml"
  attacks="$src/attacks/baseline.xml"
  title="freeway"
else
  game="${SUMO_HOME:-/usr/share/sumo}/tools/game"
  cfg="$game/A10KW.sumocfg"
  [ -f "$cfg" ] || { echo "bench_network: $cfg not found (install sumo-tools)" >&2; exit 1; }
  "$root/tools/a10kw_experiment.sh" "$tmp/a10kw" > /dev/null
  exp="$tmp/a10kw/experiment.xml"
  attacks="$tmp/a10kw/attacks/baseline.xml"
  title="A10KW"
fi
grep -q 'supervisor="sumo"' "$exp" || { echo "bench_network: $exp is not supervisor=\"sumo\"" >&2; exit 1; }
seed="$(attr "$exp" sumo seed)"; share="$(attr "$exp" acc share)"
acc_seed="$(attr "$exp" acc seed)"; acc_type="$(attr "$exp" acc setType)"
cruise="$(attr "$exp" controller cruiseSpeed)"; [ -n "$cruise" ] || cruise="$(attr "$exp" controller speedMax)"
for v in seed share acc_seed acc_type cruise; do
  [ -n "${!v}" ] || { echo "bench_network: no $v in $exp" >&2; exit 1; }
done
ml_opts=(--share "$share" --seed "$acc_seed" --acc-type "$acc_type" --cruise "$cruise" --)

if [ "$mode" = freeway ]; then
  # Plain SUMO: the same flows, a share of them of a vType with SUMO's ACC model. SUMO 1.15
  # ignores a vTypeDistribution's probabilities="..." when it lists vTypes="..." (each vType's
  # own probability counts, default 1: the old probabilities="0.76 0.04 0.2" gave 50 % ACC), so
  # the ACC vType gets probability share / (1 - share) beside hdv 0.95 + truck 0.05.
  [ "$(python3 -c 'import sys, xml.etree.ElementTree as T
r = T.parse(sys.argv[1]).getroot()
print(" ".join(r.find("vType[@id=\"%s\"]" % v).get("probability", "1") for v in ("hdv", "truck")))' \
    "$src/freeway.rou.xml")" = "0.95 0.05" ] ||
    { echo "bench_network: freeway.rou.xml: expected hdv probability 0.95, truck 0.05" >&2; exit 1; }
  cp "$src/freeway.net.xml" "$src/freeway.det.xml" "$tmp/"
  p_acc="$(awk -v s="$share" 'BEGIN { printf "%.6g", s / (1 - s) }')"
  sed -e "s|<vTypeDistribution id=\"humans\" vTypes=\"hdv truck\"/>|<vType id=\"acc_sumo\" probability=\"$p_acc\" $acc_sumo/>\n    <vTypeDistribution id=\"humans\" vTypes=\"hdv truck acc_sumo\"/>|" \
    "$src/freeway.rou.xml" > "$tmp/freeway.rou.xml"
  grep -q acc_sumo "$tmp/freeway.rou.xml" || { echo "bench_network: could not patch the route file" >&2; exit 1; }
  cp "$src/freeway.sumocfg" "$tmp/plain.sumocfg"
  sumo_args=(--end "$end" --seed "$seed" "${common[@]}")
  plain_cmd=("$sumo_bin" -c "$tmp/plain.sumocfg" "${sumo_args[@]}")
  ml_sumo_args=(-c "$src/freeway.sumocfg" "${sumo_args[@]}")
  variants=(plain minimal-libsumo minimal-libsumo-all minimal-libsumo-all-subs minimal-libtraci
            minimal-libtraci-all acc-attack acc-attack-subs acc-attack-traci)
else
  # Plain SUMO: the installed config; each vType of its route files becomes a distribution of
  # itself (probability 1 - share) and an ACC-model vType (share; the vTypes' own probability
  # attributes, see above). Outputs into the run's folder: SUMO joins
  # --output-prefix to the config's folder, so the prefix climbs to / first.
  climb="$(printf '../%.0s' {1..64})"
  routes=""; adds=""
  IFS=, read -r -a files <<< "$(attr "$cfg" route-files value)"
  mkdir -p "$tmp/plain-routes"
  p_human="$(awk -v s="$share" 'BEGIN { printf "%.6g", 1 - s }')"
  for f in "${files[@]}"; do
    out="$tmp/plain-routes/$(basename "$f")"
    sed -E "s|<vType id=\"([^\"]+)\"([^>]*)/>|<vType id=\"\1__human\" probability=\"$p_human\"\2/><vType id=\"\1__acc\" probability=\"$share\" $acc_sumo/><vTypeDistribution id=\"\1\" vTypes=\"\1__human \1__acc\"/>|" \
      "$game/$f" > "$out"
    routes="${routes:+$routes,}$out"
  done
  grep -q '__acc' "$tmp/plain-routes/"* || { echo "bench_network: could not patch the route files" >&2; exit 1; }
  IFS=, read -r -a files <<< "$(attr "$cfg" additional-files value)"
  for f in "${files[@]}"; do adds="${adds:+$adds,}$game/$f"; done
  sumo_args=(--end "$end" --seed "$seed" "${common[@]}")
  mkdir -p "$tmp/sumo-out/plain" "$tmp/sumo-out/minimal-libsumo"
  plain_cmd=("$sumo_bin" -c "$cfg" --route-files "$routes" "${sumo_args[@]}"
             --output-prefix "$climb${tmp#/}/sumo-out/plain/")
  ml_sumo_args=(-c "$cfg" --additional-files "$adds,$tmp/a10kw/acc.add.xml" "${sumo_args[@]}"
                --output-prefix "$climb${tmp#/}/sumo-out/minimal-libsumo/")
  variants=(plain minimal-libsumo minimal-libsumo-all acc-attack)
fi
run_args=(run "$exp" --attacks "$attacks" --trajectories none --end "$end" --no-progress)

set_cmd() {  # set_cmd VARIANT: the command line in cmd
  case "$1" in
    plain)              cmd=("${plain_cmd[@]}") ;;
    minimal-libsumo)    cmd=("${ml}_libsumo" "${ml_opts[@]}" "${ml_sumo_args[@]}") ;;
    minimal-libsumo-all) cmd=("${ml}_libsumo" --read-all getters "${ml_opts[@]}" "${ml_sumo_args[@]}") ;;
    minimal-libsumo-all-subs) cmd=("${ml}_libsumo" --read-all subscriptions "${ml_opts[@]}" "${ml_sumo_args[@]}") ;;
    minimal-libtraci)   cmd=("${ml}_libtraci" "${ml_opts[@]}" "${ml_sumo_args[@]}") ;;
    minimal-libtraci-all) cmd=("${ml}_libtraci" --read-all subscriptions "${ml_opts[@]}" "${ml_sumo_args[@]}") ;;
    acc-attack)         cmd=("$bin" "${run_args[@]}" --out "$tmp/out/$1") ;;
    acc-attack-subs)    cmd=("$bin" "${run_args[@]}" --read subscriptions --out "$tmp/out/$1") ;;
    acc-attack-traci)   cmd=("$bin" "${run_args[@]}" --engine traci --out "$tmp/out/$1") ;;
  esac
}
rss_of() { awk -F': ' '/Maximum resident set size/ { print $2 }' "$1"; }
now() { date +%s.%N; }
run_one() {  # run_one VARIANT REPETITION: appends the wall time to $tmp/time/VARIANT.wall
  local v="$1" r="$2" t0 t1
  set_cmd "$v"
  rm -rf "$tmp/out/$v"; mkdir -p "$tmp/out"
  local server="$tmp/time/$v.$r.server"
  printf '%q ' "${cmd[@]}" > "$tmp/time/$v.cmd"
  t0=$(now)
  if ! BENCH_SERVER_TIME="$server" /usr/bin/time -v -o "$tmp/time/$v.$r" "${cmd[@]}" \
       > "$tmp/time/$v.$r.log" 2>&1; then
    tail -n 20 "$tmp/time/$v.$r.log" >&2; echo "bench_network: $v failed: ${cmd[*]}" >&2; exit 1
  fi
  t1=$(now)
  case "$v" in *traci)  # wait for the sumo server to exit (its time file is written then)
    for _ in $(seq 100); do [ -s "$server" ] && break; sleep 0.1; done ;;
  esac
  awk -v a="$t1" -v b="$t0" 'BEGIN { printf "%.3f\n", a - b }' >> "$tmp/time/$v.wall"
}
median() { sort -g "$1" | awk '{ x[NR] = $1 } END { print (NR % 2 ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2) }'; }
peak() {  # peak VARIANT [server]: the largest peak RSS over the repetitions [MB]
  local f m=0 k
  for f in "$tmp"/time/"$1".*[0-9]${2:+.server}; do
    [ -s "$f" ] || continue
    k=$(rss_of "$f"); [ "${k:-0}" -gt "$m" ] && m=$k
  done
  awk -v k="$m" 'BEGIN { printf "%.0f", k / 1024 }'
}

echo "$title, ${end} s simulated at 0.1 s, ${share} ACC (seed $acc_seed), SUMO seed $seed, $repeats paired repetitions" >&2
echo "acc-attack: $bin" >&2
for r in $(seq "$repeats"); do
  for v in "${variants[@]}"; do run_one "$v" "$r"; done
  echo "  repetition $r done" >&2
done

declare -A med
printf '%-20s %9s %9s %9s %14s\n' variant median_s min_s max_s peak_RSS_MB
for v in "${variants[@]}"; do
  med[$v]=$(median "$tmp/time/$v.wall")
  rss="$(peak "$v")"
  case "$v" in *traci) rss="$rss + $(peak "$v" server)" ;; esac
  printf '%-20s %9.2f %9.2f %9.2f %14s\n' "$v" "${med[$v]}" "$(sort -g "$tmp/time/$v.wall" | head -n 1)" \
    "$(sort -g "$tmp/time/$v.wall" | tail -n 1)" "$rss"
done
ratio() {  # ratio NAME A B: A / B of the medians, if both were run
  [ -n "${med[$2]:-}" ] && [ -n "${med[$3]:-}" ] || return 0
  awk -v n="$1" -v a="${med[$2]}" -v b="${med[$3]}" 'BEGIN { printf "%-42s %6.2f\n", n, a / b }'
}
echo "ratios of medians:"
ratio "acc-attack / equal-work minimal loop" acc-attack minimal-libsumo-all
ratio "acc-attack / ACC-only minimal loop" acc-attack minimal-libsumo
ratio "equal-work loop: subscriptions / getters" minimal-libsumo-all-subs minimal-libsumo-all
ratio "acc-attack subscriptions / getters" acc-attack-subs acc-attack
ratio "acc-attack traci / equal-work libtraci loop" acc-attack-traci minimal-libtraci-all
ratio "acc-attack traci / ACC-only libtraci loop" acc-attack-traci minimal-libtraci
ratio "minimal loop (libsumo) / plain" minimal-libsumo plain
ratio "acc-attack / plain" acc-attack plain
ratio "acc-attack traci / acc-attack" acc-attack-traci acc-attack

# What each controller drove (repetition 1): the minimal loop's own count, acc-attack's summary.
ml_count="$(sed -n 's/^controlled //p' "$tmp/time/minimal-libsumo.1.log") of $(sed -n 's/^departed //p' "$tmp/time/minimal-libsumo.1.log") departed"
aa_count="$(python3 -c 'import json, sys; n = json.load(open(sys.argv[1]))["network"]
print(n["acc_vehicles"], "of", n["vehicles_departed"], "departed")' "$tmp/out/acc-attack/summary.json" 2>/dev/null || echo "?")"
echo "controlled: minimal loop $ml_count; acc-attack $aa_count"
