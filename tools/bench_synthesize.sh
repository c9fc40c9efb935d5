#!/usr/bin/env bash
# Evaluations per second of `acc-attack synthesize`, one binary against another (issue 33,
# "Synthesis ten times faster"; docs/synthesis.md "Speed"). The study: the `all` target of
# scenarios/paper/study_synthesize.xml (experiment_detect.xml: radar noise and the four detectors,
# g1 = r1 s with the consistent relative speed and a smooth ramp-in, 20 training seeds) with 24
# evaluations (GN_ISRES 16, population 12, + LN_COBYLA 8) and confirm="none" (no SUMO
# afterwards: the command is the search, the attack-free baseline runs and the validation).
# Runs are paired and alternate (repetition r runs OLD then NEW when r is odd, NEW then OLD when
# even); printed: per binary the median wall time, the median evaluations per second (the
# evaluations of searches.d/ over the command's wall time) and the median CPU time (user + sys),
# and the ratios NEW / OLD. The searches must agree: every evaluated point (x, objective,
# violation) and the best point, each to 1e-9 (relative to max(1, |value|)); else exit 1.
# Run it under the build lock so that nothing else runs meanwhile:
#   flock /tmp/acc-build.lock tools/bench_synthesize.sh OLD_BIN NEW_BIN 5
#
# Usage: tools/bench_synthesize.sh OLD_BIN NEW_BIN [RUNS=3]
# BENCH_KEEP=1 keeps the temporary folder (the output folders, /usr/bin/time reports).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 2 ] || { echo "usage: tools/bench_synthesize.sh OLD_BIN NEW_BIN [RUNS=3]" >&2; exit 2; }
old="$1"
new="$2"
runs="${3:-3}"
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "bench_synthesize: $b is not an executable" >&2; exit 2; }
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "bench_synthesize: RUNS=$runs, expected an integer >= 1" >&2; exit 2; }
src="$root/scenarios/paper"
tmp="$(mktemp -d)"
trap 'if [ -n "${BENCH_KEEP:-}" ]; then echo "bench_synthesize: kept $tmp" >&2; else rm -rf "$tmp"; fi' EXIT

# The study: study_synthesize.xml with absolute paths, the `all` target only, 24 evaluations.
sed -e "s|experiment=\"experiment_detect.xml\"|experiment=\"$src/experiment_detect.xml\"|" \
    -e "s|attacks=\"study_synthesize_attacks.xml\"|attacks=\"$src/study_synthesize_attacks.xml\"|" \
    -e 's|globalEvals="60"|globalEvals="16"|' -e 's|localEvals="30"|localEvals="8"|' \
    -e 's|confirm="sumo"|confirm="none"|' \
    -e '/<target id="\(none\|consistency\|kalman\|rdc\|crosscheck\|consistency_kalman\)"/d' \
    "$src/study_synthesize.xml" > "$tmp/study.xml"
for pattern in "$src/experiment_detect.xml" 'globalEvals="16"' 'localEvals="8"' 'confirm="none"' '<target id="all"'; do
  grep -qF "$pattern" "$tmp/study.xml" || { echo "bench_synthesize: study_synthesize.xml changed ($pattern not made)" >&2; exit 1; }
done
[ "$(grep -c '<target ' "$tmp/study.xml")" = 1 ] || { echo "bench_synthesize: more than the target 'all' left" >&2; exit 1; }

run_one() {  # run_one NAME BIN REPETITION: wall seconds and CPU seconds to $tmp/NAME.times
  local name="$1" bin="$2" r="$3" out="$tmp/out.$1.$3" t0 t1 rc=0
  t0=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$tmp/time.$name.$r" "$bin" synthesize "$tmp/study.xml" --out "$out" \
    --no-progress > "$tmp/log.$name.$r" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  # Exit 1: the target is infeasible at this budget (a result, as the shipped study's "all"
  # target can be); anything else is a failure.
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then
    echo "bench_synthesize: $bin exited $rc (log: $tmp/log.$name.$r)" >&2
    cat "$tmp/log.$name.$r" >&2
    exit 1
  fi
  python3 - "$out" "$t0" "$t1" "$tmp/time.$name.$r" >> "$tmp/$name.times" <<'EOF'
import glob, json, sys
out, t0, t1, timefile = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
evals = sum(len(json.load(open(f))["path"]) for f in glob.glob(out + "/searches.d/*.json"))
user, system = (float(x) for x in open(timefile).read().split()[-2:])
print(t1 - t0, user + system, evals)
EOF
}

for r in $(seq 1 "$runs"); do
  if [ $((r % 2)) -eq 1 ]; then
    run_one old "$old" "$r"; run_one new "$new" "$r"
  else
    run_one new "$new" "$r"; run_one old "$old" "$r"
  fi
done

python3 - "$tmp" "$runs" <<'EOF'
import glob, json, statistics, sys
tmp, runs = sys.argv[1], int(sys.argv[2])
rows = {}
for name in ("old", "new"):
    t = [tuple(float(x) for x in line.split()) for line in open(f"{tmp}/{name}.times")]
    rows[name] = {"wall": statistics.median(x[0] for x in t),
                  "cpu": statistics.median(x[1] for x in t),
                  "eps": statistics.median(x[2] / x[0] for x in t),
                  "evals": int(t[0][2]), "walls": [x[0] for x in t]}
for name in ("old", "new"):
    r = rows[name]
    print(f"{name}: {r['evals']} evaluations, wall median {r['wall']:.3f} s "
          f"({' '.join(f'{w:.3f}' for w in r['walls'])}), {r['eps']:.2f} evaluations/s, "
          f"CPU median {r['cpu']:.3f} s")
print(f"ratio new/old: evaluations/s {rows['new']['eps'] / rows['old']['eps']:.2f}x, "
      f"CPU time {rows['old']['cpu'] / rows['new']['cpu']:.2f}x less")

# The searches of every run against the first old run's: every evaluated point and the best.
def record(out):
    files = sorted(glob.glob(out + "/searches.d/*.json"))
    return [json.load(open(f)) for f in files]
def close(a, b):
    if a is None or b is None:
        return a is None and b is None, 0.0
    d = abs(a - b) / max(1.0, abs(a))
    return d <= 1e-9, d
ref = record(f"{tmp}/out.old.1")
worst, bad = 0.0, []
for name in ("old", "new"):
    for r in range(1, runs + 1):
        rec = record(f"{tmp}/out.{name}.{r}")
        if len(rec) != len(ref):
            bad.append(f"{name} run {r}: {len(rec)} searches, expected {len(ref)}")
            continue
        for a, b in zip(ref, rec):
            if a["found"] != b["found"] or len(a["path"]) != len(b["path"]):
                bad.append(f"{name} run {r}: found {b['found']} / {len(b['path'])} points, "
                           f"expected {a['found']} / {len(a['path'])}")
                continue
            pairs = [(a["value"], b["value"])] + list(zip(a["x"] or [], b["x"] or []))
            for pa, pb in zip(a["path"], b["path"]):
                pairs += list(zip(pa["x"], pb["x"])) + [(pa["value"], pb["value"]),
                                                        (pa["violation"], pb["violation"])]
                if pa["feasible"] != pb["feasible"]:
                    bad.append(f"{name} run {r}: feasibility of {pa['x']} differs")
            for x, y in pairs:
                ok, d = close(x, y)
                worst = max(worst, d)
                if not ok:
                    bad.append(f"{name} run {r}: {y} instead of {x} (relative {d:.3g})")
best = ref[0]["x"] if ref and ref[0]["found"] else None
print("best point:", best if best is not None else
      "none (infeasible at this budget; the least infeasible point is compared with the others)")
print(f"largest difference of any evaluated point, objective or violation from old run 1: {worst:.3g} (relative)")
if bad:
    print("bench_synthesize: the searches differ beyond 1e-9:\n  " + "\n  ".join(bad[:20]), file=sys.stderr)
    sys.exit(1)
print("same searches to 1e-9")
EOF
