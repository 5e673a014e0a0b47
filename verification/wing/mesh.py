#!/usr/bin/env python3
"""The AGARD 445.6 wing's C-H mesh (paper Figs. 8 and 12): planform and partial view of the mesh.

Usage: mesh.py AEROMOL PROJECT_DIR OUT_DIR [--coarsening N]

Builds the mesh of models/agard445_6_steady.toml (193 x 33 x 41, the paper's size), writes it as a
formatted Plot3D file and checks, from the file alone:
  - the wall's leading and trailing edges follow the planform: quarter-chord sweep 45 deg, leading
    edge 46.74 deg, root chord 1, tip chord 0.65903, semispan 1.36388 root chords;
  - the 1591 finite-element points of the mode shapes (../shared/data/agard445.6, or the copy in
    models/agard445.6) lie on that planform (within 0.5 % of the root chord);
  - the boundaries found: wall, wake/tip cut, symmetry root and far field, as aeromol prints them;
  - every cell volume is positive (aeromol refuses the mesh otherwise).
Plots: planform.png (Fig. 8: the wall's grid in plan view, the tip cut beyond it, the FE points),
mesh_view.png (Fig. 12: the root-plane grid about the section, and the wall-normal grid lines
across the span and beyond the tip).
Exit status 1 if a check fails.
"""
import os
import subprocess
import sys

import numpy as np

ROOT_CHORD_M = 0.5587


def read_plot3d_formatted(path):
    with open(path) as f:
        tokens = f.read().split()
    nblocks = int(tokens[0])
    assert nblocks == 1
    ni, nj, nk = (int(t) for t in tokens[1:4])
    vals = np.array(tokens[4:4 + 3 * ni * nj * nk], dtype=float)
    xyz = vals.reshape(3, nk, nj, ni)  # Fortran order: i fastest
    return xyz.transpose(0, 3, 2, 1)  # [coord, i, j, k]


def fe_points(project):
    for d in (os.path.join(project, "models", "agard445.6"), os.path.join(project, "..", "shared", "data", "agard445.6")):
        p = os.path.join(d, "agard_modes.csv")
        if os.path.exists(p):
            data = np.genfromtxt(p, delimiter=",", skip_header=1)
            # file: x chordwise, y spanwise, z normal (m) -> aeromol: x, z spanwise, in root chords
            return data[:, 1] / ROOT_CHORD_M, data[:, 2] / ROOT_CHORD_M
    return None


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    coarsening = 1
    if "--coarsening" in sys.argv:
        coarsening = int(sys.argv[sys.argv.index("--coarsening") + 1])
        args = [a for a in args if a != str(coarsening)]
    aeromol, project, out = args[:3]
    os.makedirs(out, exist_ok=True)
    grid = os.path.join(out, "wing.x")
    cmd = [aeromol, "mesh", os.path.join(project, "models", "agard445_6_steady.toml"), "--write", grid,
           "--format", "formatted", "--set", f"mesh.coarsening={coarsening}"]
    report = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    print(report)
    X = read_plot3d_formatted(grid)
    ni, nj, nk = X.shape[1:]
    failures = []

    # The wall from the layout aeromol printed: j-min faces of kind "wall".
    wall_i, wall_k = None, None
    for line in report.splitlines():
        if line.startswith("j-min face") and line.endswith(": wall"):
            parts = line.split()
            wall_i = [int(v) for v in parts[2][3:-1].split(",")]
            wall_k = [int(v) for v in parts[3][3:-2].split(",")]
    for kind in ("wall", "wake-cut", "symmetry", "far-field"):
        if f": {kind}" not in report:
            failures.append(f"no {kind} boundary in the layout")
    if wall_i is None:
        print("FAIL: no wall found")
        return 1
    te, tip_layers = wall_i[0], wall_k[1]
    tip = tip_layers - 1  # the last layer is the one that closes the tip
    le = (ni - 1) // 2
    z = X[2, 0, 0, :]
    xle = X[0, le, 0, :tip + 1]
    xte = X[0, te, 0, :tip + 1]
    chord = xte - xle
    semispan = z[tip]
    qc = xle + 0.25 * chord
    sweep_qc = np.degrees(np.arctan(np.polyfit(z[:tip + 1], qc, 1)[0]))
    sweep_le = np.degrees(np.arctan(np.polyfit(z[:tip + 1], xle, 1)[0]))
    lin_err = np.max(np.abs(np.polyval(np.polyfit(z[:tip + 1], xle, 1), z[:tip + 1]) - xle))
    print(f"mesh {ni}x{nj}x{nk}; wing on planes 0..{tip}; semispan {semispan:.5f}; root chord {chord[0]:.5f}; "
          f"tip chord {chord[-1]:.5f}; quarter-chord sweep {sweep_qc:.3f} deg; leading-edge sweep {sweep_le:.3f} deg")
    checks = [("semispan", semispan, 0.762 / ROOT_CHORD_M, 1e-9), ("root chord", chord[0], 1.0, 1e-9),
              ("tip chord", chord[-1], 0.3682 / ROOT_CHORD_M, 1e-9), ("quarter-chord sweep", sweep_qc, 45.0, 1e-6),
              ("leading-edge sweep", sweep_le, 46.74, 0.01), ("leading edge straight", lin_err, 0.0, 1e-9)]
    for name, got, want, tol in checks:
        if abs(got - want) > tol:
            failures.append(f"{name} {got} (expected {want} within {tol})")

    fe = fe_points(project)
    if fe is not None:
        fx, fz = fe
        c = np.interp(fz, z[:tip + 1], chord)
        x0 = np.interp(fz, z[:tip + 1], xle)
        # The FE model closes the tip with a rounded cap that reaches 7.4 mm beyond the semispan:
        # those points are reported, the others must lie on the planform chordwise.
        on_span = fz <= semispan
        outside = np.maximum(x0 - fx, fx - (x0 + c))[on_span]
        worst = float(np.max(outside))
        print(f"{len(fx)} FE points: {on_span.sum()} within the semispan, furthest outside the planform chordwise by "
              f"{worst:.2e} root chords; {len(fx) - on_span.sum()} on the FE model's tip cap, up to "
              f"{(fz.max() - semispan) * ROOT_CHORD_M * 1000:.1f} mm beyond the semispan")
        if worst > 0.005:
            failures.append(f"FE points outside the planform by {worst:.4f} root chords")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # Fig. 8: planform.
    fig, ax = plt.subplots(figsize=(7, 6))
    for k in range(nk):
        i0, i1 = (te, le + 1) if k <= tip else (0, le + 1)
        ax.plot(X[0, i0:i1, 0, k], X[2, i0:i1, 0, k], color="tab:blue" if k <= tip else "0.7", lw=0.5)
    for i in range(0, le + 1):
        kk = slice(0, tip + 1) if i >= te else slice(0, nk)
        ax.plot(X[0, i, 0, kk], X[2, i, 0, kk], color="tab:blue" if i >= te else "0.7", lw=0.5)
    outline_x = [xle[0], xle[-1], xte[-1], xte[0], xle[0]]
    outline_z = [0, semispan, semispan, 0, 0]
    ax.plot(outline_x, outline_z, "k-", lw=1.5, label="planform (45 deg quarter-chord sweep, taper 0.659)")
    if fe is not None:
        ax.plot(fe[0], fe[1], ".", ms=1.5, color="tab:red", label="FE points of the mode shapes (1591)")
    ax.set_xlim(-0.3, 3.2)
    ax.set_ylim(-0.1, 2.4)
    ax.set_aspect("equal")
    ax.set_xlabel("x / root chord")
    ax.set_ylabel("z / root chord (span)")
    ax.set_title(f"AGARD 445.6: wall grid (blue) and tip cut (grey), {ni}x{nj}x{nk}")
    ax.legend(loc="upper left", fontsize=8)
    fig.savefig(os.path.join(out, "planform.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)

    # Fig. 12: partial views of the mesh: the root (symmetry) plane about the section, and the
    # plane of wall-normal lines from the upper surface's mid-chord line, across the span and the
    # collapsed sections beyond the tip.
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    for j in range(nj):
        a.plot(X[0, :, j, 0], X[1, :, j, 0], color="0.3", lw=0.3)
    for i in range(ni):
        a.plot(X[0, i, :, 0], X[1, i, :, 0], color="0.3", lw=0.3)
    a.plot(X[0, te:ni - te, 0, 0], X[1, te:ni - te, 0, 0], color="tab:blue", lw=1.2)
    a.set_xlim(-0.6, 1.8)
    a.set_ylim(-0.8, 0.8)
    a.set_aspect("equal")
    a.set_xlabel("x / root chord")
    a.set_ylabel("y / root chord")
    a.set_title("root plane k = 0 (symmetry plane)")
    im = le + (ni - 1 - te - le) // 2
    for j in range(nj):
        b.plot(X[2, im, j, :], X[1, im, j, :], color="0.3", lw=0.3)
    for k in range(nk):
        b.plot(X[2, im, :, k], X[1, im, :, k], color="tab:blue" if k <= tip else "0.6", lw=0.3)
    b.axvline(semispan, color="tab:red", lw=0.8, ls="--", label="tip")
    b.set_xlim(0, 2.6)
    b.set_ylim(-0.05, 1.2)
    b.set_xlabel("z / root chord (span)")
    b.set_ylabel("y / root chord")
    b.set_title(f"wall-normal lines from the upper surface's mid-chord line (i = {im})")
    b.legend(fontsize=8)
    fig.suptitle(f"AGARD 445.6 C-H mesh {ni}x{nj}x{nk}, partial views")
    fig.savefig(os.path.join(out, "mesh_view.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)

    for f in failures:
        print("FAIL:", f)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
