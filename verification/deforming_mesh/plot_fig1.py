#!/usr/bin/env python3
"""Runs aeromol_fig1_plunge and draws paper Fig. 1 (mesh at rest, plunged up and down one chord)
plus the smallest-cell-area history. usage: plot_fig1.py FIG1_BIN OUT_DIR [steps] [p] [sweeps]"""
import csv, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

exe, out = sys.argv[1:3]
run = subprocess.run([exe, out] + sys.argv[3:], capture_output=True, text=True)
print(run.stdout, run.stderr, end="")
if run.returncode != 0:
    sys.exit(run.returncode)


def mesh(name):
    rows = list(csv.DictReader(open(os.path.join(out, name))))
    ni = max(int(r["i"]) for r in rows) + 1
    nj = max(int(r["j"]) for r in rows) + 1
    x = [[0.0] * ni for _ in range(nj)]
    y = [[0.0] * ni for _ in range(nj)]
    for r in rows:
        x[int(r["j"])][int(r["i"])] = float(r["x"])
        y[int(r["j"])][int(r["i"])] = float(r["y"])
    return x, y


fig, axes = plt.subplots(1, 4, figsize=(18, 4.5))
for ax, (name, title) in zip(axes[:3], [("mesh_rest.csv", "(a) original grid"),
                                        ("mesh_up.csv", "(b) plunge upward one chord"),
                                        ("mesh_down.csv", "(c) plunge downward one chord")]):
    x, y = mesh(name)
    for j in range(len(x)):
        ax.plot(x[j], y[j], "k-", lw=0.5)
    for i in range(len(x[0])):
        ax.plot([x[j][i] for j in range(len(x))], [y[j][i] for j in range(len(x))], "k-", lw=0.5)
    ax.set_xlim(-1.5, 2.5)
    ax.set_ylim(-2.0, 2.0)
    ax.set_aspect("equal")
    ax.set_title(title)
h = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
axes[3].plot([float(r["t_over_T"]) for r in h], [float(r["min_area_ratio"]) for r in h], label="min cell area / initial")
axes[3].plot([float(r["t_over_T"]) for r in h], [float(r["plunge"]) for r in h], "--", label="plunge (chords)")
axes[3].set_xlabel("t / T")
axes[3].legend()
axes[3].grid(True, lw=0.3)
fig.suptitle("43 x 11 C-mesh about the NACA 0012, spring-analogy deforming mesh (paper Fig. 1)")
fig.savefig(os.path.join(out, "fig1.png"), dpi=100, bbox_inches="tight")
print("wrote", os.path.join(out, "fig1.png"))
