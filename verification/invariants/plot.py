#!/usr/bin/env python3
"""Runs aeromol_verify_invariants, writes OUT/invariants.csv and a bar chart OUT/invariants.png.
usage: plot.py VERIFY_INVARIANTS_BIN OUT_DIR"""
import csv, io, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

exe, out = sys.argv[1:3]
os.makedirs(out, exist_ok=True)
run = subprocess.run([exe], capture_output=True, text=True)
with open(os.path.join(out, "invariants.csv"), "w") as f:
    f.write(run.stdout)
rows = list(csv.DictReader(io.StringIO(run.stdout)))
labels = [f"{r['mesh']}\n{r['flux']}\n{r['limiter']}" for r in rows]
fig, ax = plt.subplots(figsize=(12, 4.5))
x = range(len(rows))
ax.bar([i - 0.2 for i in x], [max(float(r["freestream_max_rate"]), 1e-18) for r in rows], 0.4,
       label="free stream: max |R/V| (uniform flow, alpha 3 deg)")
ax.bar([i + 0.2 for i in x], [max(float(r["conservation_rel_error"]), 1e-18) for r in rows], 0.4,
       label="conservation: |sum R - boundary flux| / sum |R|")
ax.set_yscale("log")
ax.axhline(1e-12, color="r", ls="--", lw=0.8, label="1e-12")
ax.set_xticks(list(x))
ax.set_xticklabels(labels, fontsize=7)
ax.set_title("Residual invariants on the 159x49 NACA 0012 C-mesh (smooth and randomly distorted)")
ax.legend(fontsize=8)
fig.savefig(os.path.join(out, "invariants.png"), dpi=110, bbox_inches="tight")
print(run.stdout)
sys.exit(run.returncode)
