#!/bin/bash
# The search behind docs/metrics.md#safety-under-an-emergency-brake (issue 31): the paper string
# under experiment_brake.xml (noise seed 1, the four detectors of experiment_detect.xml, <safety>)
# with a radar offset attack on v2 (spacing="OFFSET" [m], relativeSpeed="consistent", smooth
# 120 s ramp from 20 s) and v1's emergency brake (<probe decel until at>), one embedded-SUMO run
# per point. Prints one CSV line per run: the collisions, the ACC vehicle's min TTC, max DRAC
# and TET, and how many detectors alarmed before the brake.
#   tools/brake_search.sh [OFFSETS [DECELS [UNTILS [ATS]]]]   (0: no attack)
#   tools/brake_search.sh "0 -10 5 10 15 20" "4 8" "6 7 8 9 10 12" 150
# Each run takes about 0.5 s; wrap a long search in flock on a shared machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${ACC_ATTACK:-$here/build/acc-attack}
offsets=${1:-"0 10"}; decels=${2:-8}; untils=${3:-10}; ats=${4:-150}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
paper=$here/scenarios/paper
echo "offset_m,decel_mps2,until_mps,at_s,collisions,first_collision_s,min_ttc_s,max_drac_mps2,tet_s,detectors_alarmed_before_brake"
for o in $offsets; do
  attacks=$paper/attacks/baseline.xml
  if [ "$o" != 0 ]; then
    attacks=$work/offset.xml
    cat > "$attacks" <<EOX
<attacks>
    <attack id="offset" type="additive" spacing="$o" relativeSpeed="consistent"
            rampIn="120" rampShape="smooth" vehicles="v2" begin="20" end="300"/>
</attacks>
EOX
  fi
  for d in $decels; do for u in $untils; do for a in $ats; do
    sed "s|<probe [^>]*/>|<probe vehicles=\"v1\" at=\"$a\" decel=\"$d\" until=\"$u\"/>|; \
         s|config=\"paper.sumocfg\"|config=\"$paper/paper.sumocfg\"|" \
        "$paper/experiment_brake.xml" > "$work/experiment.xml"
    "$bin" run "$work/experiment.xml" --attacks "$attacks" --out "$work/run" --no-progress --force > /dev/null
    python3 - "$o" "$d" "$u" "$a" "$work/run/summary.json" <<'EOP'
import json, sys
o, d, u, a, path = sys.argv[1:]
s = json.load(open(path))
n = s["safety"]["network"]
before = sum(1 for v in s["detection"].values()
             if v["first_alarm_s"] is not None and v["first_alarm_s"] < float(a))
c = s["collisions"]
first = min(x["time"] for x in c) if c else ""
print(f"{o},{d},{u},{a},{len(c)},{first},{n['min_ttc_s']},{n['max_drac_mps2']},{n['tet_s']},{before}")
EOP
  done; done; done
done
