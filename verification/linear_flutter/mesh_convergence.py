#!/usr/bin/env python3
"""Verification: the linear flutter point on nested meshes (issue 15 item 6).

usage: mesh_convergence.py AEROMOL_BIN SOURCE_DIR OUT_DIR [LEVELS] [--nj NJ] [--domain200]
       (default 3 levels: 321x97, 161x49, 81x25)

Isogai Case A on NACA 0012, M 0.8, far field at 15 chords. The finest mesh is (80 f + 1) x (24 f + 1)
with f = 2^(LEVELS-1); the others are its coarsenings by 2, 4, ... (mesh.coarsening keeps every n-th
grid line), so the meshes are nested as in verification/grid_convergence. Writes
OUT_DIR/mesh_convergence.{csv,json,png}: Qbar_f, omega_f and sigma_1, omega_1 at Qbar 0.5 per mesh,
with the observed order and a Richardson estimate from the three finest meshes.

--domain200: the same family on the large domain where Qbar_f has settled in the far-field
distance (far field 200 chords, outward steps <= 1 chord on the finest mesh, a sponge layer in
the outer 100 chords; far_field.py), with the finest mesh 321 x 285 (--nj overrides it; NJ - 1 must
be divisible by 2^(LEVELS-1)) and the iterative path over Qbar 0.35-0.6."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    domain200 = "--domain200" in sys.argv
    nj_option = sys.argv[sys.argv.index("--nj") + 1] if "--nj" in sys.argv else None
    args = [a for a in sys.argv[1:] if a not in ("--domain200", "--nj", nj_option)]
    exe, src, out = args[:3]
    levels = int(args[3]) if len(args) > 3 else 3
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "isogai_case_a.toml")
    f = 2 ** (levels - 1)
    nj = int(nj_option) if nj_option else (285 if domain200 and levels == 3 else 24 * f + 1)
    if (nj - 1) % f:
        sys.exit(f"mesh_convergence.py: --nj {nj}: NJ - 1 must be divisible by {f} for {levels} nested levels")
    base = ["--set", f"mesh.ni={80 * f + 1}", "--set", f"mesh.nj={nj}", "--set", "flutter.arnoldi_check=false",
            "--set", "flutter.sensitivities=false", "--set", "flutter.classical=false"]
    if domain200:
        base += ["--set", "mesh.far_field_chords=200", "--set", "mesh.normal_max_spacing=1",
                 "--set", "scheme.sponge_length=100", "--set", "scheme.sponge_strength=0.5",
                 "--set", "flutter.linear_solver=iterative", "--set", "flutter.qbar_first=0.35",
                 "--set", "flutter.qbar_last=0.6", "--set", "steady.residual_drop=8",
                 "--set", "steady.max_iterations=2000"]
    rows = []
    for n in [2 ** k for k in range(levels - 1, -1, -1)]:  # coarsest first
        d = os.path.join(out, f"coarsening{n}")
        if not os.path.exists(os.path.join(d, "flutter.json")):
            subprocess.run([exe, "flutter", case, "-q", "--out", d, "--set", f"mesh.coarsening={n}"] + base, check=True)
        with open(os.path.join(d, "flutter.json")) as fh:
            s = json.load(fh)
        m = s["modes"][0]
        k = min(range(len(m["qbar"])), key=lambda i: abs(m["qbar"][i] - 0.5))
        rows.append({"coarsening": n, "ni": s["mesh"]["ni"], "nj": s["mesh"]["nj"], "cells": s["mesh"]["cells"],
                     "qbar_flutter": s["qbar_flutter"], "omega_flutter_over_omega_alpha": s["omega_flutter_over_omega_alpha"],
                     "sigma1_at_qbar_0.5": m["sigma_over_omega_alpha"][k], "omega1_at_qbar_0.5": m["omega_over_omega_alpha"][k],
                     "wall_seconds": s["wall_seconds"]})
        r = rows[-1]
        print(f"{r['ni']}x{r['nj']}: Qbar_f {r['qbar_flutter']:.5f} w_f/w_a {r['omega_flutter_over_omega_alpha']:.5f} | "
              f"Qbar 0.5: sigma1 {r['sigma1_at_qbar_0.5']:+.5f} ({r['wall_seconds']:.0f} s)", flush=True)
    summary = {"rows": rows}
    if len(rows) >= 3:
        for key in ("qbar_flutter", "sigma1_at_qbar_0.5"):
            q1, q2, q3 = (rows[-3][key], rows[-2][key], rows[-1][key])  # coarse, medium, fine
            ratio = (q1 - q2) / (q2 - q3) if q2 != q3 else float("nan")
            order = math.log(ratio) / math.log(2) if ratio > 0 else float("nan")
            rich = q3 + (q3 - q2) / (2 ** order - 1) if math.isfinite(order) and order > 0 else float("nan")
            summary[key] = {"observed_order": order, "richardson": rich if math.isfinite(rich) else None}
            print(f"{key}: observed order {order:.2f}, Richardson {rich:.5f}" if math.isfinite(rich)
                  else f"{key}: not in the asymptotic range (ratio {ratio:.3f}), no Richardson estimate")
    with open(os.path.join(out, "mesh_convergence.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "mesh_convergence.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    h = [1.0 / math.sqrt(r["cells"]) for r in rows]
    ax[0].plot(h, [r["qbar_flutter"] for r in rows], "o-")
    ax[1].plot(h, [r["sigma1_at_qbar_0.5"] for r in rows], "o-")
    for a, lab in zip(ax, ("linear flutter Qbar_f", "sigma_1 / omega_alpha at Qbar 0.5")):
        a.set_xlabel("1 / sqrt(cells)")
        a.set_ylabel(lab)
        a.set_xlim(left=0)
        for r, x in zip(rows, h):
            a.annotate(f"{r['ni']}x{r['nj']}", (x, r["qbar_flutter"] if a is ax[0] else r["sigma1_at_qbar_0.5"]), fontsize=8)
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8, " + ("far field 200 chords (steps <= 1, sponge 100)" if domain200
                 else "far field 15 chords") + ": linear flutter on nested meshes")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "mesh_convergence.png"), dpi=110)


if __name__ == "__main__":
    main()
