#!/usr/bin/env python3
"""Verification (b): grid convergence of CD for NACA 0012, M 0.8, alpha 0.

usage: run.py AEROMOL_BIN SOURCE_DIR OUT_DIR [LEVELS]
LEVELS (default 3) exactly nested C-meshes: the finest has (80*2^(L-1)+1) x (24*2^(L-1)+1) points,
56*2^(L-1)+1 on the airfoil and wall spacing 0.004/2^(L-2) c (L = 3: 321x97, 0.002 c); the others
are its coarsenings by 2, 4, ... (mesh.coarsening keeps every n-th grid line), down to 81x25.
Reports CD per level, the observed order from the three finest levels,
p = log2((CD_4h - CD_2h) / (CD_2h - CD_h)), and the Richardson estimate CD_h + (CD_h - CD_2h)/(2^p - 1);
writes OUT_DIR/grid_convergence.{csv,json,png}. Checks that CD converges monotonically with an
observed order in [0.5, 3] (the asymptotic range of a shock-capturing scheme)."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    exe, src, out = sys.argv[1:4]
    levels = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "naca0012_steady.toml")
    f = 2 ** (levels - 1)
    base = ["--set", f"mesh.ni={80 * f + 1}", "--set", f"mesh.nj={24 * f + 1}",
            "--set", f"mesh.airfoil_points={56 * f + 1}",
            "--set", f"mesh.wall_spacing={0.004 / 2 ** (levels - 2)}", "--set", "output.vtk=false",
            "--set", "steady.max_iterations=100"]
    rows = []
    for n in [2 ** k for k in range(levels - 1, -1, -1)]:
        d = os.path.join(out, f"coarsening{n}")
        subprocess.run([exe, "run", case, "--out", d, "-q", "--set", f"mesh.coarsening={n}"] + base, check=True)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        rows.append({"coarsening": n, "ni": s["mesh"]["ni"], "nj": s["mesh"]["nj"], "cells": s["mesh"]["cells"],
                     "cd": s["cd"], "cl": s["cl"], "drop": s["residual_drop_orders"], "wall_seconds": s["wall_seconds"]})
        print(f"{s['mesh']['ni']}x{s['mesh']['nj']}: CD = {s['cd']:.7f} (drop {s['residual_drop_orders']:.1f}, "
              f"{s['wall_seconds']:.1f} s)")
    c4, c2, c1 = (r["cd"] for r in rows[-3:])
    ratio = (c4 - c2) / (c2 - c1)
    p = math.log(ratio) / math.log(2.0) if ratio > 0 else float("nan")
    rich = c1 + (c1 - c2) / (2.0 ** p - 1.0) if ratio > 0 else float("nan")
    print(f"observed order p = {p:.2f}; Richardson CD = {rich:.7f}")
    with open(os.path.join(out, "grid_convergence.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "grid_convergence.json"), "w") as f:
        json.dump({"levels": rows, "observed_order": p, "richardson_cd": rich}, f, indent=2)
    h = [1.0 / math.sqrt(r["cells"]) for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(h, [r["cd"] for r in rows], "o-", label="aeromol")
    if math.isfinite(rich):
        ax[0].plot([0.0], [rich], "r*", ms=10, label=f"Richardson, p = {p:.2f}")
    ax[0].set_xlabel("h = 1/sqrt(cells)")
    ax[0].set_ylabel("CD")
    ax[0].set_xlim(left=0)
    ax[0].legend()
    ax[0].grid(True, lw=0.3)
    diffs = [abs(a["cd"] - b["cd"]) for a, b in zip(rows, rows[1:])]
    ax[1].loglog(h[1:], diffs, "o-", label="|CD(h) - CD(2h)|")
    ax[1].loglog(h[1:], [diffs[0] * (hh / h[1]) for hh in h[1:]], "k--", lw=0.8, label="slope 1")
    ax[1].set_xlabel("h")
    ax[1].legend()
    ax[1].grid(True, which="both", lw=0.3)
    fig.suptitle("NACA 0012, M 0.8, alpha 0: grid convergence of CD (nested C-meshes)")
    fig.savefig(os.path.join(out, "grid_convergence.png"), dpi=110, bbox_inches="tight")
    cds = [r["cd"] for r in rows]
    # In the asymptotic range a shock-capturing scheme shows an order between about 1 and 2;
    # anything outside [0.5, 3] means the meshes are not there yet (and the check fails).
    ok = all(a > b for a, b in zip(cds, cds[1:])) and 0.5 <= p <= 3.0
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
