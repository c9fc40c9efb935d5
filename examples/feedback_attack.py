#!/usr/bin/python3
"""A closed-loop attack with the stepping interface: during [50, 80) s the attacker keeps the
perceived spacing of the ACC vehicle v2 at a target (20 m), whatever the true spacing is,
and leaves the relative speed alone. No XML attack file: the falsification is set each step.

Run from the repository root after the build (tools/run-paper.sh or tools/build.sh):
    PYTHONPATH=build/python /usr/bin/python3 examples/feedback_attack.py
"""
import accattack

EXPERIMENT = "scenarios/paper/experiment.xml"
TARGET_M = 20.0

with accattack.Simulation(EXPERIMENT) as sim:
    obs = sim.observations
    while obs is not None:
        for o in obs:
            if 50 <= o["t"] < 80 and o["has_leader"]:
                sim.set_attack(o["vehicle"], ds=TARGET_M - o["s"])  # perceived = target
        obs = sim.step()
run = sim.close()

t = run.trajectories
v2 = t[t["vehicle"] == "v2"]
attacked = v2[v2["attack_active"] == 1]
print("attacked steps: %d, perceived spacing %.3f..%.3f m, true spacing %.1f..%.1f m"
      % (len(attacked), attacked["perceived_spacing_m"].min(), attacked["perceived_spacing_m"].max(),
         attacked["spacing_m"].min(), attacked["spacing_m"].max()))
print("ASV %.4f m/s, v2's minimum speed %.2f m/s, collisions: %d"
      % (run.summary["asv_mps"], v2["speed_mps"].min(), len(run.summary["collisions"])))
