#!/usr/bin/env python3
"""The price of a mitigation from a sweep's results.csv (a study with <mitigationActions> and
<noiseSeeds>, e.g. scenarios/paper/study_mitigate_price.xml): per action, over the noise seeds,
the runs, ACC vehicles switched, switches, false switches, time in fallback, ASV ("-" without <metrics>),
throughput, mean speed, total fuel and collisions, and the change of throughput and fuel against `none` (the same
runs without mitigation). Usage: tools/mitigation_price.py OUT/results.csv [--markdown]"""
import csv
import math
import sys


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def mean(xs):
    xs = [x for x in xs if not math.isnan(x)]
    return sum(xs) / len(xs) if xs else math.nan


def fmt(f, x):
    """x formatted, or "-" for a metric the runs do not have (ASV without <metrics>)."""
    return "-" if math.isnan(x) else f % x


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(argv[1], newline="")))
    markdown = "--markdown" in argv
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        sys.exit("%d failed runs in %s" % (len(bad), argv[1]))
    actions = []
    for r in rows:
        if r["mitigation_action"] not in actions:
            actions.append(r["mitigation_action"])
    by = {a: [r for r in rows if r["mitigation_action"] == a] for a in actions}
    ref = by.get("none", [])
    ref_tp = mean([num(r["network.throughput_vph"]) for r in ref])
    ref_fuel = mean([num(r["network.fuel_total_l"]) for r in ref])
    # Throughput is arrivals per hour: on a network no vehicle leaves within the run (the paper
    # string) it is 0 for every run and says nothing; it is shown as "-" then.
    arrivals = any(num(r["network.throughput_vph"]) > 0 for r in rows)
    head = ["action", "runs", "ACC vehicles", "vehicles switched", "switches", "false switches",
            "time in fallback [s]", "ASV [m/s]", "throughput [veh/h]", "vs none", "mean speed [m/s]",
            "fuel total [L]", "vs none", "collisions"]
    out = []
    for a in actions:
        rs = by[a]
        total = lambda k: sum(0 if math.isnan(num(r.get(k))) else num(r.get(k)) for r in rs)
        tp = mean([num(r["network.throughput_vph"]) for r in rs])
        fuel = mean([num(r["network.fuel_total_l"]) for r in rs])
        with_m = a != "none"
        out.append([a, str(len(rs)), "%.1f" % mean([num(r["network.acc_vehicles"]) for r in rs]),
                    "%d" % total("mitigation.vehicles_switched") if with_m else "-",
                    "%d" % total("mitigation.switches") if with_m else "-",
                    "%d" % total("mitigation.false_switches") if with_m else "-",
                    "%.1f" % total("mitigation.time_in_fallback_s") if with_m else "-",
                    fmt("%.4f", mean([num(r["asv_mps"]) for r in rs])),
                    "%.1f" % tp if arrivals else "-",
                    "%+.2f%%" % (100 * (tp / ref_tp - 1)) if ref and ref_tp else "-",
                    "%.3f" % mean([num(r["network.speed_mean_mps"]) for r in rs]),
                    "%.3f" % fuel, "%+.2f%%" % (100 * (fuel / ref_fuel - 1)) if ref else "-",
                    "%d" % total("collisions")])
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for o in out:
            print("| " + " | ".join(o) + " |")
    else:
        w = [max(len(h), *(len(o[i]) for o in out)) for i, h in enumerate(head)]
        print("  ".join(h.rjust(w[i]) for i, h in enumerate(head)))
        for o in out:
            print("  ".join(x.rjust(w[i]) for i, x in enumerate(o)))
    print("(sums over the %d runs of each action; throughput, speed and fuel are means per run%s)"
          % (len(ref or rows), "" if arrivals else "; throughput: no vehicle left the network"))


if __name__ == "__main__":
    main(sys.argv)
