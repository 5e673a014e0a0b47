#!/usr/bin/env python3
"""Verification (b): grid convergence of CD for NACA 0012, M 0.8, alpha 0.

usage: run.py AEROMOL_BIN SOURCE_DIR OUT_DIR [--levels 3]
Three exactly nested C-meshes: the 321x97 mesh (225 points on the airfoil, wall spacing 0.002 c)
and its coarsenings by 2 (161x49) and 4 (81x25) (mesh.coarsening keeps every n-th grid line).
Reports CD per level, the observed order p = log2((CD4 - CD2) / (CD2 - CD1)) and the Richardson
estimate CD1 + (CD1 - CD2) / (2^p - 1); writes OUT_DIR/grid_convergence.{csv,json,png}.
Checks that CD converges monotonically with an observed order > 1."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    exe, src, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "naca0012_steady.toml")
    base = ["--set", "mesh.ni=321", "--set", "mesh.nj=97", "--set", "mesh.airfoil_points=225",
            "--set", "mesh.wall_spacing=0.002", "--set", "output.vtk=false"]
    rows = []
    for n in (4, 2, 1):
        d = os.path.join(out, f"coarsening{n}")
        subprocess.run([exe, "run", case, "--out", d, "-q", "--set", f"mesh.coarsening={n}"] + base, check=True)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        rows.append({"coarsening": n, "ni": s["mesh"]["ni"], "nj": s["mesh"]["nj"], "cells": s["mesh"]["cells"],
                     "cd": s["cd"], "cl": s["cl"], "drop": s["residual_drop_orders"], "wall_seconds": s["wall_seconds"]})
        print(f"{s['mesh']['ni']}x{s['mesh']['nj']}: CD = {s['cd']:.7f} (drop {s['residual_drop_orders']:.1f}, "
              f"{s['wall_seconds']:.1f} s)")
    c4, c2, c1 = (r["cd"] for r in rows)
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
    ax[0].plot([0.0], [rich], "r*", ms=10, label=f"Richardson, p = {p:.2f}")
    ax[0].set_xlabel("h = 1/sqrt(cells)")
    ax[0].set_ylabel("CD")
    ax[0].set_xlim(left=0)
    ax[0].legend()
    ax[0].grid(True, lw=0.3)
    err = [abs(r["cd"] - rich) for r in rows]
    ax[1].loglog(h, err, "o-", label="|CD - CD_Richardson|")
    ax[1].loglog(h, [err[-1] * (hh / h[-1]) ** 2 for hh in h], "k--", lw=0.8, label="slope 2")
    ax[1].set_xlabel("h")
    ax[1].legend()
    ax[1].grid(True, which="both", lw=0.3)
    fig.suptitle("NACA 0012, M 0.8, alpha 0: grid convergence of CD (nested C-meshes)")
    fig.savefig(os.path.join(out, "grid_convergence.png"), dpi=110, bbox_inches="tight")
    ok = c4 > c2 > c1 and p > 1.0
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
