#!/usr/bin/env bash
# Compares two sets of run folders made by tools/reference-runs.sh: every trajectories.csv and
# vehicles.csv byte for byte, every summary.json without its "command" line (it names the
# output folder). Prints each difference; exits 1 if there is one.
# Usage: tools/compare-runs.sh A B
set -uo pipefail
a="$1"; b="$2"; status=0
for d in "$a"/*/; do
  name="$(basename "$d")"
  if [ ! -d "$b/$name" ]; then echo "missing in $b: $name"; status=1; continue; fi
  for f in trajectories.csv vehicles.csv; do
    if [ -f "$d/$f" ] || [ -f "$b/$name/$f" ]; then
      cmp -s "$d/$f" "$b/$name/$f" || { echo "differs: $name/$f"; status=1; }
    fi
  done
  if ! diff -q <(grep -v '"command":' "$d/summary.json") <(grep -v '"command":' "$b/$name/summary.json") > /dev/null; then
    echo "differs: $name/summary.json"; status=1
  fi
done
cmp -s "$a/exits.txt" "$b/exits.txt" 2>/dev/null || { [ ! -f "$a/exits.txt" ] && [ ! -f "$b/exits.txt" ]; } || { echo "exit codes differ"; status=1; }
[ $status -eq 0 ] && echo "identical: $(ls -d "$a"/*/ | wc -l) run folders"
exit $status
