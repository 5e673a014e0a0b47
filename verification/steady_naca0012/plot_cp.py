#!/usr/bin/env python3
"""Upper-surface Cp of a steady aeromol run (paper Fig. 3 layout: -Cp up), with the sonic Cp*.

usage: plot_cp.py RESULT_DIR [more RESULT_DIRs, labelled by their directory names]
Writes RESULT_DIR/cp.png (first directory) and prints the shock position on the upper surface
(steepest pressure rise)."""
import csv, json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(d):
    xs, ys, cps = [], [], []
    with open(os.path.join(d, "surface.csv")) as f:
        for row in csv.DictReader(f):
            xs.append(float(row["x"])); ys.append(float(row["y"])); cps.append(float(row["cp"]))
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    return xs, ys, cps, summary


def shock_position(x, cp):
    pts = sorted(zip(x, cp))
    best, xs = 0.0, float("nan")
    for (x0, c0), (x1, c1) in zip(pts, pts[1:]):
        if x1 > x0 and (c1 - c0) / (x1 - x0) > best:
            best, xs = (c1 - c0) / (x1 - x0), 0.5 * (x0 + x1)
    return xs


def main():
    dirs = sys.argv[1:]
    if not dirs:
        sys.exit("usage: plot_cp.py RESULT_DIR [...]")
    fig, ax = plt.subplots(figsize=(7, 5))
    for d in dirs:
        x, y, cp, s = load(d)
        up = [(xi, ci) for xi, yi, ci in zip(x, y, cp) if yi >= 0.0]
        up.sort()
        xu, cu = [p[0] for p in up], [p[1] for p in up]
        xs = shock_position(xu, cu)
        label = f"{os.path.basename(os.path.normpath(d))}: CL={s['cl']:.1e}, CD={s['cd']:.5f}"
        ax.plot(xu, [-c for c in cu], "o-", ms=2.5, lw=1, label=label)
        print(f"{d}: upper-surface shock at x/c = {xs:.3f}; cl = {s['cl']:.3e}, cd = {s['cd']:.6f}, cm = {s['cm']:.3e}")
    case = load(dirs[0])[3]["case"]
    m, g = case["flow"]["mach"], case["flow"]["gamma"]
    cpstar = 2.0 / (g * m * m) * (((2.0 + (g - 1.0) * m * m) / (g + 1.0)) ** (g / (g - 1.0)) - 1.0)
    ax.axhline(-cpstar, color="gray", ls="--", lw=0.8, label=f"sonic, Cp* = {cpstar:.3f}")
    ax.set_xlabel("x/c")
    ax.set_ylabel("-Cp (upper surface)")
    ax.set_title(f"NACA 0012, M = {m}, alpha = {case['flow']['alpha_deg']} deg (Euler)")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8)
    out = os.path.join(dirs[0], "cp.png")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
