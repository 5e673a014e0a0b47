#!/usr/bin/env python3
"""The AGARD 445.6 modes on the CFD surface (paper Figs. 10 and 11).

Usage: modes.py AEROMOL PROJECT_DIR OUT_DIR

Runs `aeromol mesh models/agard445_6.toml --modes` (the infinite-plate spline from the 1591
finite-element points to the wall nodes of the paper's 193 x 33 x 41 mesh, as the aeroelastic run
carries them) and checks, then plots:
  - the upper and lower wall nodes above each other move alike (mid-surface motion);
  - the first bending mode grows along the leading edge (no decrease above 1e-3 of its peak) and
    its largest normal deflection
    is the table's (0.0376 m per unit q = 0.0673 root chords, within 3 %);
  - the root barely moves (below 1e-3 of each mode's peak);
  - the normal deflection at the FE points' own planform positions, interpolated from the mesh
    nodes, agrees with the table within 3 % of each mode's peak (a check of the whole transfer:
    file axes, spline and the mesh's planform).
Plots: modes_contours.png (Fig. 11: normal deflection contours on the planform), modes_oblique.png
(Fig. 10: oblique views of the deflected surface). Exit status 1 if a check fails.
"""
import os
import subprocess
import sys

import numpy as np

ROOT_CHORD_M = 0.5587


def main():
    aeromol, project, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    csv = os.path.join(out, "wall_modes.csv")
    subprocess.run([aeromol, "mesh", os.path.join(project, "models", "agard445_6.toml"), "--modes", csv], check=True,
                   capture_output=True)
    d = np.genfromtxt(csv, delimiter=",", names=True)
    i, k = d["i"].astype(int), d["k"].astype(int)
    x, z = d["x"], d["z"]
    ni = int(i.max() + i.min())  # te + (ni - 1 - te) = ni - 1
    le = ni // 2
    failures = []
    peaks = []
    for m in range(1, 5):
        dy = d[f"dy{m}"]
        peak = np.abs(dy).max()
        peaks.append(peak)
        # Upper and lower nodes above each other.
        key = {(a, b): v for a, b, v in zip(i, k, dy)}
        pair = max(abs(v - key[(ni - a, b)]) for (a, b), v in key.items() if (ni - a, b) in key)
        root = np.abs(dy[k == 0]).max()
        print(f"mode {m}: peak normal deflection {peak:.5f} root chords per unit q; upper/lower difference "
              f"{pair:.2e}; root {root / peak:.2e} of the peak")
        if pair > 1e-9 * peak:
            failures.append(f"mode {m}: upper and lower nodes move apart by {pair}")
        if root > 1e-3 * peak:
            failures.append(f"mode {m}: the root moves by {root / peak:.2e} of the peak")
    if abs(peaks[0] - 0.0376 / ROOT_CHORD_M) > 0.03 * peaks[0]:
        failures.append(f"mode 1 peak {peaks[0]} (table: {0.0376 / ROOT_CHORD_M})")
    le_line = d["dy1"][(i == le)]
    drop = -np.diff(le_line).min()
    print(f"mode 1 along the leading edge: largest decrease between span stations {drop / peaks[0]:.2e} of the peak")
    if drop > 1e-3 * peaks[0]:  # measured 1.8e-4 (the spline near the clamped root)
        failures.append("mode 1 is not monotone along the leading edge")

    # The FE table's normal deflection at its own planform positions, from the mesh's upper nodes.
    fe = np.genfromtxt(os.path.join(project, "models", "agard445.6", "agard_modes.csv"), delimiter=",", skip_header=1)
    fx, fz = fe[:, 1] / ROOT_CHORD_M, fe[:, 2] / ROOT_CHORD_M
    upper = i >= le
    from scipy.interpolate import griddata
    semispan = z[k == k.max() - 1].max()
    inside = fz <= semispan
    for m in range(1, 5):
        pred = griddata(np.c_[x[upper], z[upper]], d[f"dy{m}"][upper], np.c_[fx[inside], fz[inside]], method="linear")
        table = fe[inside, 3 + 3 * m] / ROOT_CHORD_M
        ok = ~np.isnan(pred)
        err = np.abs(pred[ok] - table[ok]).max() / peaks[m - 1]
        print(f"mode {m}: at {ok.sum()} FE points within the semispan the mesh's deflection differs from the table "
              f"by at most {100 * err:.2f} % of the peak")
        if err > 0.03:
            failures.append(f"mode {m}: {100 * err:.2f} % from the table at its own points")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = ["first bending", "first torsion", "second bending", "second torsion"]
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.5), sharey=True)
    for m, ax in enumerate(axes, start=1):
        dy = d[f"dy{m}"][upper]
        lim = np.abs(dy).max()
        t = ax.tricontourf(x[upper], z[upper], dy / lim, levels=np.linspace(-1, 1, 21), cmap="RdBu_r")
        ax.tricontour(x[upper], z[upper], dy / lim, levels=[0.0], colors="k", linewidths=1.0)
        ax.set_aspect("equal")
        ax.set_title(f"mode {m}: {names[m - 1]}")
        ax.set_xlabel("x / root chord")
    axes[0].set_ylabel("z / root chord (span)")
    fig.colorbar(t, ax=axes, shrink=0.8, label="normal deflection / peak (black: nodal line)")
    fig.savefig(os.path.join(out, "modes_contours.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)

    fig = plt.figure(figsize=(14, 9))
    for m in range(1, 5):
        ax = fig.add_subplot(2, 2, m, projection="3d")
        dy = d[f"dy{m}"][upper]
        scale = 0.25 / np.abs(dy).max()  # a deflection of a quarter root chord at the peak
        ax.plot_trisurf(x[upper], z[upper], d["y"][upper] + scale * dy, cmap="viridis", linewidth=0.1,
                        antialiased=True)
        ax.plot_trisurf(x[upper], z[upper], d["y"][upper], color="0.85", alpha=0.3, linewidth=0)
        ax.set_title(f"mode {m}: {names[m - 1]} (peak drawn as 0.25 root chords)")
        ax.set_xlabel("x")
        ax.set_ylabel("z (span)")
        ax.set_zlabel("y")
        ax.view_init(elev=25, azim=-60)
        ax.set_box_aspect((2.2, 1.5, 0.6))
    fig.savefig(os.path.join(out, "modes_oblique.png"), dpi=120, bbox_inches="tight")
    plt.close(fig)
    for f in failures:
        print("FAIL:", f)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
