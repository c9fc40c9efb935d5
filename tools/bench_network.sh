#!/usr/bin/env bash
# Network benchmark: the freeway scenario (3 lanes, 9 km, ~5,500 veh/h) at 20 % ACC
# penetration, run three ways on the same machine, and the ratios of their wall times:
#   plain    sumo alone, the ACC share driven by SUMO's own ACC car-following model (the floor)
#   embedded acc-attack run (libsumo in-process, state read by subscriptions)
#   traci    acc-attack run --engine traci (libtraci against a sumo process)
# plus embedded with --read getters (one call per value) to show what subscriptions save.
# No attack, no trajectory log (--trajectories none), step 0.1 s.
# Usage: tools/bench_network.sh [END_S=600] [REPEATS=3]; needs build/acc-attack.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
end="${1:-600}"
repeats="${2:-3}"
bin="${ACC_ATTACK_BIN:-$root/build/acc-attack}"
src="$root/scenarios/freeway"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Plain SUMO: the same flows, 20 % of them of a vType with SUMO's ACC model.
cp "$src/freeway.net.xml" "$src/freeway.det.xml" "$tmp/"
sed -e 's|<vTypeDistribution id="humans" vTypes="hdv truck"/>|<vType id="acc_sumo" vClass="passenger" carFollowModel="ACC" length="5" minGap="2" maxSpeed="30" accel="1.4" decel="2.5" emergencyDecel="4.5" speedFactor="1" speedDev="0"/>\n    <vTypeDistribution id="humans" vTypes="hdv truck acc_sumo" probabilities="0.76 0.04 0.2"/>|' \
  "$src/freeway.rou.xml" > "$tmp/freeway.rou.xml"
grep -q acc_sumo "$tmp/freeway.rou.xml" || { echo "bench_network: could not patch the route file" >&2; exit 1; }
cp "$src/freeway.sumocfg" "$tmp/plain.sumocfg"

cat > "$tmp/experiment.xml" <<XML
<experiment>
  <sumo config="$src/freeway.sumocfg" step-length="0.1" end="$end" seed="1"/>
  <controller id="ovrv" model="OVRV" sensorRange="200" supervisor="sumo"/>
  <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
  <output trajectories="none"/>
</experiment>
XML

now() { date +%s.%N; }
measure() {  # name command...: best of $repeats wall times
  local name="$1"; shift
  local best=""
  for _ in $(seq "$repeats"); do
    local t0 t1
    t0=$(now); "$@" > /dev/null 2>&1; t1=$(now)
    local dt; dt=$(awk -v a="$t1" -v b="$t0" 'BEGIN { print a - b }')
    if [ -z "$best" ] || awk -v a="$dt" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$dt; fi
  done
  printf '%-22s %8.2f s\n' "$name" "$best" >&2
  echo "$best"
}

echo "freeway, ${end} s simulated at 0.1 s, 20 % ACC, best of $repeats:" >&2
plain=$(measure plain-sumo sumo -c "$tmp/plain.sumocfg" --end "$end" --step-length 0.1 --seed 1 \
  --no-step-log true --no-warnings true --collision.mingap-factor 0 --collision.action warn)
embedded=$(measure acc-attack-embedded "$bin" run "$tmp/experiment.xml" --no-progress --out "$tmp/e")
getters=$(measure embedded-getters "$bin" run "$tmp/experiment.xml" --no-progress --read getters --out "$tmp/g")
traci=$(measure acc-attack-traci "$bin" run "$tmp/experiment.xml" --no-progress --engine traci --out "$tmp/t")
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
echo "embedded / plain  = $(ratio "$embedded" "$plain")"
echo "getters / plain   = $(ratio "$getters" "$plain")"
echo "traci / plain     = $(ratio "$traci" "$plain")"
echo "traci / embedded  = $(ratio "$traci" "$embedded")"
