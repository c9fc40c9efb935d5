#!/usr/bin/env bash
# Writes an acc-attack experiment around the A10KW scenario that ships with Debian's sumo-tools
# (/usr/share/sumo/tools/game/A10KW.sumocfg: the OSM motorway A10 "Südlicher Berliner Ring" near
# Königs Wusterhausen, two 3-lane directions of about 2.75 km with one interchange, plus local
# roads; 6,889 vehicles over 0-1800 s). Nothing is copied: the scenario is used in place.
#
# Usage: tools/a10kw_experiment.sh [OUT_DIR]      (default: results/a10kw-scenario/ in the repo)
# Writes into OUT_DIR:
#   acc.rou.xml         the vType "acc" that acc-attack switches a seeded share of departures to
#   a10kw.sumocfg       the installed A10KW.sumocfg re-saved by sumo itself (--save-configuration):
#                       same net, routes, times and processing options, with absolute paths to
#                       the installed files, plus acc.rou.xml as a first route file (where
#                       acc-attack's scenario reader finds vTypes); only the additional files
#                       differ (see below)
#   experiment.xml      20 % ACC (OVRV, seed Table 2), step 0.1 s, 0-1800 s, seed 42
#   attacks/{baseline,stealthy,outside_c,trigger}.xml
# and prints the path of experiment.xml. Run it with
#   build/acc-attack run "$(tools/a10kw_experiment.sh)" --out out/a10kw
#
# Why a re-saved config and not A10KW.sumocfg itself: its additional file
# (tools/game/input_additional.add.xml) writes tlsstate.xml and netstate.xml next to itself, in
# /usr/share/sumo/tools/game/. As a normal user sumo then stops with "Could not build output file
# '/usr/share/sumo/tools/game/tlsstate.xml' (Permission denied)"; as root it writes into the
# package's directory. a10kw.sumocfg loads only the scenario's polygons (A10KW/osm.poly.xml).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
GAME="${SUMO_HOME:-/usr/share/sumo}/tools/game"
INSTALLED="$GAME/A10KW.sumocfg"
OUT="${1:-$ROOT/results/a10kw-scenario}"

[[ -f "$INSTALLED" ]] || { echo "a10kw_experiment: $INSTALLED not found (install sumo-tools)" >&2; exit 1; }
[[ -f "$GAME/A10KW/osm.poly.xml" ]] || { echo "a10kw_experiment: $GAME/A10KW/osm.poly.xml not found" >&2; exit 1; }
command -v sumo >/dev/null || { echo "a10kw_experiment: sumo not found" >&2; exit 1; }
mkdir -p "$OUT/attacks"
OUT="$(cd "$OUT" && pwd)"

cat > "$OUT/acc.rou.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by tools/a10kw_experiment.sh. The ACC vehicle of the A10KW experiment: acc-attack
     switches a seeded share of departures to this vType and drives its longitudinal control
     with the OVRV law (seed Table 2: accelMax 1.4, decelMax 2.5); SUMO keeps its lane changes.
     Same car-following parameters as scenarios/freeway/freeway.rou.xml. The A10KW humans are
     SUMO's default Krauss model (vTypes veh_passenger, veh_mw_passenger, veh_mwb_passenger,
     passenger, truck_truck, truck_mw_truck, truck_mwb_truck: sigma 0.8, speedFactor
     normc(1, 0.1)). -->
<routes>
    <vType id="acc" vClass="passenger" carFollowModel="IDM" length="5" minGap="2" maxSpeed="30"
           accel="1.4" decel="2.5" emergencyDecel="4.5" tau="1.5" delta="4" speedFactor="1" speedDev="0"
           color="red"/>
</routes>
EOF

# sumo re-saves the installed configuration with every file path made absolute; acc.rou.xml is
# then put first in its route files, relative to OUT_DIR (so the folder can be moved).
(cd "$OUT" && sumo -c "$INSTALLED" --additional-files "$GAME/A10KW/osm.poly.xml" \
                   --save-configuration a10kw.sumocfg >/dev/null)
python3 - "$OUT/a10kw.sumocfg" "$INSTALLED" <<'EOF'
import re, sys
path, installed = sys.argv[1], sys.argv[2]
text = open(path).read()
# drop the date stamp and the empty header comment sumo writes; say where the file comes from
text = re.sub(r"\n+<!-- generated on [^\n]*\n-->\n+", "\n", text)
note = ("<!-- Written by tools/a10kw_experiment.sh: " + installed + " re-saved by\n"
        "     sumo itself (option save-configuration), with acc.rou.xml (the vType acc) as first route file.\n"
        "     Same net, routes, end 1800 s, step 0.5 s (acc-attack overrides the step with the\n"
        "     experiment's), ignore-route-errors, time-to-teleport 0 (no teleports). Additional\n"
        "     files: only A10KW/osm.poly.xml; the installed input_additional.add.xml writes\n"
        "     tlsstate.xml and netstate.xml into " + installed.rsplit("/", 1)[0] + "/. -->\n")
text, n = re.subn(r'(<route-files value=")', r'\1acc.rou.xml,', text, count=1)
assert n == 1, "no <route-files> in the re-saved config"
text = text.replace("<configuration", note + "<configuration", 1)
open(path, "w").write(text)
EOF

cat > "$OUT/experiment.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by tools/a10kw_experiment.sh: the A10KW motorway scenario of sumo-tools, used in place
     through a10kw.sumocfg. 6,889 vehicles are loaded (departures 0-1800 s; plain SUMO leaves
     about 600 of them waiting for insertion at 1800 s, a backlog of the scenario itself).
     A seeded 20 % of all departures (motorway and local traffic, cars and trucks) become OVRV ACC
     vehicles with the vType "acc" (acc.rou.xml). Step 0.1 s as in the other experiments (the
     installed config uses 0.5 s). speedMax (the cruise speed) is the motorway limit 27.78 m/s
     (100 km/h); ramps and local roads are signed 5.56-22.22 m/s.
     Motorway edges for triggerEdge (lanes, length): westbound 290296351 (3, 960 m),
     240042212 (4, 266 m, off-ramp diverges), 151495040 (3, 145 m), 264308374 (4, 173 m, on-ramp
     merges), 399250313 (3, 168 m), 264308373 (3, 1039 m); eastbound 264306385 (3, 1197 m),
     264308375 (4, 140 m, off-ramp), 264308383 (3, 226 m), 4054057 (4, 195 m, on-ramp merges),
     264308376 (3, 995 m). -->
<experiment>
    <sumo config="a10kw.sumocfg" step-length="0.1" end="1800" seed="42"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="27.78" sensorRange="200"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/stealthy.xml"/>
    <output trajectories="acc" period="1"/>
</experiment>
EOF

cat > "$OUT/attacks/baseline.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Baseline: no attack. -->
<attacks/>
EOF
cat > "$OUT/attacks/stealthy.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Case-3-like attack (seed Example 1 with r1 = r2 = -0.9), in the set C: g' = -0.9.
     A seeded half of the ACC fleet perceives 10 % of its true spacing and relative speed
     during [600, 1200) s. -->
<attacks>
    <attack id="stealthy" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            share="0.5" seed="3" begin="600" end="1200"/>
</attacks>
EOF
cat > "$OUT/attacks/outside_c.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Case-5-like attack, outside C: g1' = 10 > 0 violates collision avoidance (eq. 3.17),
     g2' = -5 < -1 violates eq. 3.12; a seeded half of the ACC fleet during [600, 1200) s:
     expect rear-end collisions. -->
<attacks>
    <attack id="outside_c" type="additive" spacing="10*s" relativeSpeed="-5*dv"
            share="0.5" seed="3" begin="600" end="1200"/>
</attacks>
EOF
cat > "$OUT/attacks/trigger.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<!-- Triggered window: the first 10 ACC departures are attacked for 60 s from the moment each
     enters the westbound merge section 264308374 (4 lanes, where the on-ramp joins); Case-3-like,
     in C. Targets that never use that edge are never attacked. -->
<attacks>
    <attack id="trigger" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            count="10" triggerEdge="264308374" duration="60"/>
</attacks>
EOF

echo "$OUT/experiment.xml"
