#!/usr/bin/env python3
"""Verification: the van Albada limiter's constant and the resolved meshes' flutter point (issue 15 item 6, session 35)

usage: limiter_epsilon.py AEROMOL_BIN SOURCE_DIR OUT_DIR

Isogai Case A on NACA 0012, M 0.8, the keys of surface_points.py (200 chords, outward steps <= 1
chord, sponge in the outer 100 chords, iterative path, curvature-corrected wall, first cell 0.004
chord and 0.001 over the leading edge's 0.1 chord, nj 247; 257 with the leading edge at 0.00025),
Qbar 0.35-0.55. Sessions 33-34 found the runs from 225 surface points on spread over 0.387-0.406
with the default scheme.limiter_epsilon = 1e-6; here the same meshes run with 1e-4 (and 321 points
with 1e-3), and 321 points with steady.residual_drop = 10. A member whose OUT_DIR/NAME/flutter.json
exists is reused. Writes OUT_DIR/limiter_epsilon.{csv,png}. Exit status 1 if a run fails or finds
no onset; 2 if the 1e-4 members from 225 points on spread by more than item 6's 0.005."""
import csv, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.ticker

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from surface_points import run_flutter  # noqa: E402

COMMON = ["mesh.far_field_chords=200.0", "mesh.normal_max_spacing=1.0", "mesh.wall_spacing=0.004",
          "scheme.wall_condition=curvature-corrected", "scheme.sponge_length=100.0", "scheme.sponge_strength=0.5",
          "scheme.far_field=free-stream", "flutter.arnoldi_check=false", "flutter.sensitivities=false",
          "flutter.classical=false", "steady.max_iterations=2000", "flutter.linear_solver=iterative",
          "flutter.qbar_first=0.35", "flutter.qbar_last=0.55"]
# name: (ni, airfoil points, leading-edge first cell, limiter epsilon, residual drop)
MEMBERS = {
    "ni159_le001_eps4": (159, 111, 0.001, 1e-4, 8),
    "ni321_le001_eps4": (321, 225, 0.001, 1e-4, 8),
    "ni321_le001_eps3": (321, 225, 0.001, 1e-3, 8),
    "ni321_le00025_eps4": (321, 225, 0.00025, 1e-4, 8),
    "ni641_le001_eps4": (641, 449, 0.001, 1e-4, 8),
    "ni641_le00025_eps4": (641, 449, 0.00025, 1e-4, 8),
    "ni321_le001_eps6_drop10": (321, 225, 0.001, 1e-6, 10),
}
# Sessions 33-34 with the default epsilon 1e-6 (leading_edge_00025_D200.csv, surface_points_D200.csv).
DEFAULT_EPS = {(159, 0.001): 0.43387, (321, 0.001): 0.38904, (641, 0.001): 0.39374, (321, 0.00025): 0.40608,
               (641, 0.00025): 0.38740}


def member(exe, src, folder, ni, naf, le, eps, drop):
    keys = COMMON + [f"mesh.ni={ni}", f"mesh.airfoil_points={naf}", f"mesh.leading_edge_spacing={le:g}",
                     f"mesh.nj={257 if le < 0.001 else 247}", f"scheme.limiter_epsilon={eps:g}",
                     f"steady.residual_drop={drop}"]
    j = run_flutter(exe, src, folder, keys, "limiter_epsilon.py")
    if j.get("qbar_flutter") is None:
        sys.exit(f"limiter_epsilon.py: {folder}: no onset over Qbar 0.35-0.55")
    return j


def main():
    exe, src, out = sys.argv[1:4]
    rows = []
    for name, (ni, naf, le, eps, drop) in MEMBERS.items():
        j = member(exe, src, os.path.join(out, name), ni, naf, le, eps, drop)
        rows.append({"member": name, "ni": ni, "airfoil_points": naf, "leading_edge_spacing": le,
                     "limiter_epsilon": eps, "residual_drop": drop, "qbar_flutter": j["qbar_flutter"],
                     "omega_flutter_over_omega_alpha": j["omega_flutter_over_omega_alpha"],
                     "qbar_flutter_epsilon_1e-6": DEFAULT_EPS.get((ni, le), ""), "wall_seconds": j["wall_seconds"]})
        print(f"{name:24s} Qbar_f {j['qbar_flutter']:.5f} w_f/w_a {j['omega_flutter_over_omega_alpha']:.5f}", flush=True)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "limiter_epsilon.csv"), "w", newline="") as f:
        csv.DictWriter(f, fieldnames=list(rows[0])).writeheader()
        csv.DictWriter(f, fieldnames=list(rows[0])).writerows(rows)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for le, marker in ((0.001, "o"), (0.00025, "s")):
        old = sorted((ni, q) for (ni, l), q in DEFAULT_EPS.items() if l == le)
        new = sorted((r["airfoil_points"], r["qbar_flutter"]) for r in rows
                     if r["leading_edge_spacing"] == le and r["limiter_epsilon"] == 1e-4 and r["residual_drop"] == 8)
        npts = {159: 111, 321: 225, 641: 449}
        ax.plot([npts[n] for n, _ in old], [q for _, q in old], marker + "--", color="C1",
                label=f"epsilon 1e-6, leading edge {le:g}")
        ax.plot([n for n, _ in new], [q for _, q in new], marker + "-", color="C0",
                label=f"epsilon 1e-4, leading edge {le:g}")
    ax.set_xscale("log")
    ax.set_xticks([111, 225, 449])
    ax.set_xticklabels(["111", "225", "449"])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("surface points")
    ax.set_ylabel("linear flutter Qbar_f")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8, 200 chords, corrected wall: the limiter's constant", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "limiter_epsilon.png"), dpi=110)
    resolved = [r["qbar_flutter"] for r in rows
                if r["airfoil_points"] >= 225 and r["limiter_epsilon"] == 1e-4]
    spread = max(resolved) - min(resolved)
    print(f"epsilon 1e-4 from 225 surface points on: Qbar_f {min(resolved):.5f}-{max(resolved):.5f} "
          f"(spread {spread:.5f})")
    if spread > 0.005:
        sys.exit(2)


if __name__ == "__main__":
    main()
