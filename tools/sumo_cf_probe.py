#!/usr/bin/env python3
"""Probe SUMO's own ACC/CACC car-following models step by step (evidence for docs/laws.md).

Runs sumo (via TraCI, /usr/share/sumo/tools) on the paper's straight road with a leader whose
speed is imposed (setSpeed, speed mode 0) and N followers driven by SUMO's carFollowModel, and
records per step what followSpeed saw (v, gap2pred, leader speed, own acceleration of the last
step) and the speed SUMO produced. --check replays every recorded step through a transcription
of MSCFModel_ACC / MSCFModel_CACC / MSCFModel::maximumSafeFollowSpeed / finalizeSpeed and prints
the largest difference (0 on sumo 1.15.0 for every case in docs/laws.md).

  tools/sumo_cf_probe.py --model CACC --leader-model CACC --profile brake --check
  tools/sumo_cf_probe.py --model ACC --step 0.05 --out acc.json
"""
import argparse, json, math, os, sys, tempfile

sys.path.insert(0, os.path.join(os.environ.get("SUMO_HOME", "/usr/share/sumo"), "tools"))
import traci  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROFILES = {
    # The issue-23 test: 25 -> 15 m/s at -1 m/s^2 from t = 20 s, hold, back to 25 from t = 50 s.
    "brake": lambda t: 25.0 if t < 20 else 25.0 - (t - 20) if t < 30 else 15.0 if t < 50
    else 15.0 + (t - 50) if t < 60 else 25.0,
    "constant20": lambda t: 20.0,
    "hard": lambda t: 25.0 if t < 10 else max(3.0, 25.0 - 8.0 * (t - 10)) if t < 30
    else min(25.0, 3.0 + 2.0 * (t - 30)),
}


def record(a):
    vtype = ('length="{L}" minGap="{g}" maxSpeed="30" accel="{acc}" decel="{dec}" emergencyDecel="{ed}" '
             'speedFactor="1" speedDev="0" tau="{tau}" collisionMinGapFactor="0"').format(
        L=a.length, g=a.min_gap, acc=a.accel, dec=a.decel, ed=a.emergency_decel, tau=a.tau)
    extra = f' tauCACCToACC="{a.tau_cacc_to_acc}"' if a.tau_cacc_to_acc else ""
    lines = ["<routes>", f'  <vType id="lead" carFollowModel="{a.leader_model}" {vtype}/>',
             f'  <vType id="f" carFollowModel="{a.model}" {vtype}{extra}/>', '  <route id="r" edges="road"/>']
    pos = 2000.0
    lines.append(f'  <vehicle id="v0" type="lead" route="r" depart="0" departPos="{pos}" departSpeed="{a.v0}"/>')
    for i in range(1, a.followers + 1):
        pos -= a.gap0 + a.length
        lines.append(f'  <vehicle id="v{i}" type="f" route="r" depart="0" departPos="{pos:.3f}" departSpeed="{a.v0}"/>')
    lines.append("</routes>")
    with tempfile.NamedTemporaryFile("w", suffix=".rou.xml", delete=False) as f:
        f.write("\n".join(lines) + "\n")
        rou = f.name
    traci.start(["sumo", "-n", os.path.join(ROOT, "scenarios/paper/paper.net.xml"), "-r", rou,
                 "--step-length", str(a.step), "--collision.action", "warn", "--no-step-log", "true",
                 "--no-warnings", "true"])
    ids = [f"v{i}" for i in range(a.followers + 1)]
    traci.simulationStep()
    missing = sorted(set(ids) - set(traci.vehicle.getIDList()))
    if missing:
        traci.close()
        sys.exit(f"SUMO delayed the insertion of {', '.join(missing)}: raise --gap0")
    traci.vehicle.setSpeedMode("v0", 0)
    rows, t, profile = [], a.step, PROFILES[a.profile]
    while t < a.end:
        row = {"t": t}
        for i, vid in enumerate(ids):
            r = {"v": traci.vehicle.getSpeed(vid), "a": traci.vehicle.getAcceleration(vid)}
            if i > 0:
                r["gap"] = traci.vehicle.getLeader(vid, 1000)[1]
            row[vid] = r
        rows.append(row)
        traci.vehicle.setSpeed("v0", profile(t))
        traci.simulationStep()
        t += a.step
    traci.close()
    os.unlink(rou)
    return rows


def acc_accel(gap, v, vl, h, L, vdes, gap_law):
    """MSCFModel_ACC::accelSpeedControl / accelGapControl (1.15, dynamic margin with L)."""
    if not gap_law:
        return -0.4 * (v - vdes)
    e = gap - h * v - (L + 2 if v < 10.8 else L + (75 / v - 5) if v <= 15.0 else L)
    if abs(e) < 0.2 and abs(v - vdes) < 0.1:
        return 0.07 * (vl - v) + 0.23 * e
    if e < 0:
        return 0.23 * (vl - v) + 0.8 * e
    return 0.8 * (vl - v) + 0.04 * e


def brake_gap(v, decel, dt):
    red = decel * dt
    n = int(v / red)
    return dt * (n * v - red * n * (n + 1) / 2)


def safe_follow(gap, v, vl, a, on_insertion):
    """MSCFModel::maximumSafeFollowSpeed, Euler, leader decel = own decel."""
    dt, b_, eps = a.step, a.decel, 0.001
    if gap >= 0:
        g = gap + brake_gap(vl, b_, dt) - eps
        if g < 0:
            x = 0.0
        else:
            b, t, s = b_ * dt, a.tau, dt
            n = math.floor(.5 - ((t + (math.sqrt(s * s + 4.0 * (s * (2.0 * g / b - t) + t * t)) * -0.5)) / s))
            x = n * b + (g - (0.5 * n * (n - 1) * b * s + n * b * t)) / (n * s + t)
    else:
        x = max(0.0, v - a.emergency_decel * dt)
    if a.decel != a.emergency_decel and not on_insertion and (v - x) / dt > a.decel + eps:
        b1 = 0.5 * v * v / (gap + 0.5 * vl * vl / a.decel) if gap > 0 else a.emergency_decel
        sd = b1 if b1 <= a.decel else 0.5 * (v * v - vl * vl) / gap
        x = max(0.0, v - min(max(1.2 * sd, a.decel), (v - x) / dt) * dt)
    return x


def law_next(a, mem, f, lead, leader_cacc):
    """One followSpeed call; returns (next speed before finalizeSpeed, new memory)."""
    gap, v, vl, dt = f["gap"], f["v"], lead["v"], a.step
    if a.model == "ACC":
        mem = 0 if gap > 120 else 1 if gap < 100 else mem
        vn = max(0.0, v + dt * acc_accel(gap, v, vl, a.tau, a.length, 30.0, mem == 1))
        return min(vn, safe_follow(gap, v, vl, a, False) + 2.0), mem
    tg, e = gap / max(0.001, v), gap - a.tau * v
    mem = 0 if (tg > 2 and e > 1.66) else 1 if tg < 1.5 else mem
    if mem == 0:
        vn = v + dt * -0.4 * (v - 30.0)
    elif not leader_cacc:
        hacc = a.tau_cacc_to_acc or 1.0
        vn = max(0.0, v + dt * acc_accel(gap, v, vl, hacc, a.length, 30.0, gap < 100))
    else:
        kp, kd = (0.45, 0.0125) if 0 < e < 0.2 and v - 30.0 < 0.1 else (0.45, 0.05) if e < 0 else (0.005, 0.05)
        vn = v + kp * e + kd * (vl - v + a.tau * f["a"])
    if round(dt * 1000) < 100:
        vn = v + dt * (vn - v) * 10
    vn = max(0.0, vn)
    vs, ov = safe_follow(gap, v, vl, a, True), min(2.0, gap)
    return (max(0.0, vs + ov) if vs + ov < vn else vn), mem


def check(a, rows):
    worst, where = 0.0, None
    for i in range(1, a.followers + 1):
        vid, mem = f"v{i}", 0
        for r0, r1 in zip(rows, rows[1:]):
            f, lead = r0[vid], r0[f"v{i - 1}"]
            vp, mem = law_next(a, mem, f, lead, a.leader_model == "CACC")
            v, dt = f["v"], a.step  # MSCFModel::finalizeSpeed
            vmin = min(max(0.0, v - a.decel * dt), max(vp, max(0.0, v - a.emergency_decel * dt)))
            vn = min(max(vp, vmin), max(vmin, min(v + a.accel * dt, 30.0)))
            err = abs(vn - r1[vid]["v"])
            if err > worst:
                worst, where = err, (vid, round(r0["t"], 3), v, f["gap"], lead["v"], vn, r1[vid]["v"])
    print(f"{a.model} behind {a.leader_model}, step {a.step}: {len(rows)} steps x {a.followers}, "
          f"max |v_next - SUMO| = {worst:.3g}", where if worst > 1e-9 else "")
    return worst


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", default="ACC", choices=["ACC", "CACC"])
    p.add_argument("--leader-model", default=None, help="carFollowModel of the leader (default: --model)")
    p.add_argument("--followers", type=int, default=3)
    p.add_argument("--profile", default="brake", choices=sorted(PROFILES))
    p.add_argument("--step", type=float, default=0.1)
    p.add_argument("--end", type=float, default=120.0)
    p.add_argument("--v0", type=float, default=25.0)
    p.add_argument("--gap0", type=float, default=40.0, help="initial bumper-to-bumper spacing [m]")
    p.add_argument("--tau", type=float, default=1.0)
    p.add_argument("--tau-cacc-to-acc", type=float, default=None)
    p.add_argument("--min-gap", type=float, default=2.5)
    p.add_argument("--length", type=float, default=5.0)
    p.add_argument("--accel", type=float, default=3.0)
    p.add_argument("--decel", type=float, default=5.0)
    p.add_argument("--emergency-decel", type=float, default=9.0)
    p.add_argument("--out", help="write the recorded steps as JSON")
    p.add_argument("--check", action="store_true", help="replay through the transcribed formulas")
    a = p.parse_args()
    a.leader_model = a.leader_model or a.model
    rows = record(a)
    if a.out:
        with open(a.out, "w") as f:
            json.dump(rows, f)
    if a.check:
        sys.exit(0 if check(a, rows) < 1e-9 else 1)


if __name__ == "__main__":
    main()
