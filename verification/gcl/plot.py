#!/usr/bin/env python3
"""Runs aeromol_verify_gcl and plots max |U - U_inf| after each step for every integrator.
usage: plot.py VERIFY_GCL_BINARY OUT_DIR [ni nj] [--rtol R]
The implicit methods' stage equations are solved to rtol R (default 1e-12): below that the test
measures the nonlinear solver, not the GCL (with rtol 1e-6 the deviation on the 159 x 49 mesh grows
to ~1e-6, see docs/unsteady.md). Exit status 1 if an integrator that the docs say preserves the GCL
goes above 1e-12 (BDF order 5 is the documented exception)."""
import csv, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

args = sys.argv[1:]
rtol = "1e-12"
if "--rtol" in args:
    i = args.index("--rtol")
    rtol = args[i + 1]
    del args[i:i + 2]
binary, out = args[0], args[1]
os.makedirs(out, exist_ok=True)
path = os.path.join(out, "gcl.csv")
res = subprocess.run([binary, path] + args[2:4], capture_output=True, text=True,
                     env=dict(os.environ, AEROMOL_GCL_RTOL=rtol))
print(res.stdout, end="")
if res.returncode != 0:
    print(res.stderr, file=sys.stderr)
    sys.exit(1)
series = {}
for r in csv.DictReader(open(path)):
    series.setdefault(r["integrator"], []).append((float(r["t"]), float(r["max_deviation"])))
fig, ax = plt.subplots(figsize=(7, 4.5))
bad = []
for name, pts in series.items():
    ax.semilogy([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], label=name)
    if max(p[1] for p in pts) > 1e-12 and "order <= 5" not in name:
        bad.append(name)
ax.axhline(1e-12, color="k", ls="--", lw=0.8, label="1e-12 (requirement)")
ax.set_xlabel("t (one period of the mesh motion)")
ax.set_ylabel("max |U - U_inf|")
ax.set_title(f"Discrete GCL, uniform flow on a deforming C-mesh (stage rtol {rtol})")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "gcl.png"), dpi=110)
if bad:
    print("GCL violated by:", ", ".join(bad))
    sys.exit(1)
