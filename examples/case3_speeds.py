#!/usr/bin/python3
"""Notebook-style: the paper's Case 3 from Python, its speed profiles from the DataFrame, drawn
with gnuplot (Debian's gnuplot-nox, as acc-attack's figures) into case3_speeds.png.

Run from the repository root after the build:
    PYTHONPATH=build/python /usr/bin/python3 examples/case3_speeds.py
"""
import subprocess

import accattack

run = accattack.run("scenarios/paper/experiment.xml",
                    attacks=[accattack.Attack("case3", spacing=lambda s: -0.9 * s,
                                              relative_speed=lambda dv: -0.9 * dv,
                                              vehicles=["v2"], begin=50, end=80)])
print("ASV %.4f m/s" % run.summary["asv_mps"])

# One column per vehicle: speed over time.
speeds = run.trajectories.pivot(index="time", columns="vehicle", values="speed_mps")
speeds = speeds[["v%d" % i for i in range(1, 11)]]
print(speeds.loc[[0.0, 50.0, 60.0, 80.0, 120.0, 200.0], ["v1", "v2", "v3", "v10"]].round(2))
speeds.to_csv("case3_speeds.dat", sep=" ", header=False)

plot = ", ".join("'case3_speeds.dat' using 1:%d with lines title 'v%d'" % (i + 1, i) for i in range(1, 11))
script = ("set terminal pngcairo size 1200,700\nset output 'case3_speeds.png'\n"
          "set xlabel 'time [s]'\nset ylabel 'speed [m/s]'\nset object 1 rect from 50,graph 0 to 80,graph 1 "
          "fc rgb '#dddddd' behind\nplot " + plot + "\n")
subprocess.run(["gnuplot"], input=script.encode(), check=True)
print("wrote case3_speeds.png")
