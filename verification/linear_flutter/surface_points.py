#!/usr/bin/env python3
"""Verification: which of the airfoil's chordwise points move the linear flutter point? (issue 15 item 6, session 34)

usage: surface_points.py AEROMOL_BIN SOURCE_DIR OUT_DIR

Isogai Case A on NACA 0012, M 0.8, the far field at 200 chords (outward steps <= 1 chord, sponge
in the outer 100 chords, iterative path), the curvature-corrected wall, first cell 0.004 chord
and 0.001 over the leading edge's 0.1 chord (nj 247), Qbar 0.35-0.55 (0.2-0.55 where that has no
onset). Session 33 found Qbar_f 0.03-0.045 lower on 321 than on 159 chordwise points; here the
surface's point count, the wake's and the surface steps at the two edges change one at a time
(mesh.airfoil_points, mesh.ni, mesh.leading_edge_surface_step, mesh.trailing_edge_surface_step):
- 159/111 and 321/225: the default meshes (cosine distribution; 24 and 48 wake intervals);
- 209/111: the wake's intervals doubled (49), the surface kept;
- 273/225: the surface's points doubled, the wake kept (24), with the default distribution, with
  the 111-point distribution's edge steps (0.0048 and 0.0064), with one edge refined to the
  225-point default's step (0.00236 at the leading edge, 0.0030 at the trailing edge), and with
  both edges at the 449-point default's (0.00118, 0.00146);
- 159/111 with the 225-point default's edge steps (fewer points between the edges).
A member whose OUT_DIR/NAME/flutter.json exists is reused. Writes OUT_DIR/surface_points.{csv,png}.
Exit status 1 if a run fails."""
import csv, json, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

COMMON = ["mesh.far_field_chords=200.0", "mesh.normal_max_spacing=1.0", "mesh.wall_spacing=0.004",
          "mesh.nj=247", "mesh.leading_edge_spacing=0.001", "scheme.wall_condition=curvature-corrected",
          "scheme.sponge_length=100.0", "scheme.sponge_strength=0.5", "scheme.far_field=free-stream",
          "flutter.arnoldi_check=false", "flutter.sensitivities=false", "flutter.classical=false",
          "steady.residual_drop=8", "steady.max_iterations=2000", "flutter.linear_solver=iterative",
          "flutter.qbar_last=0.55"]
# name: (ni, airfoil points, leading-edge step, trailing-edge step; 0: the default distribution)
MEMBERS = {
    "ni159": (159, 111, 0.0, 0.0),
    "ni321": (321, 225, 0.0, 0.0),
    "wake209": (209, 111, 0.0, 0.0),
    "surf273": (273, 225, 0.0, 0.0),
    "mid273": (273, 225, 0.004827, 0.00643),
    "le273": (273, 225, 0.002363, 0.00643),
    "te273": (273, 225, 0.004827, 0.002993),
    "fine273": (273, 225, 0.001183, 0.001457),
    "edges159": (159, 111, 0.002363, 0.002993),
}


def run_flutter(exe, src, folder, keys, script):
    """OUT/flutter.json of `aeromol flutter` on Isogai Case A with `keys`, run unless it exists (exit on failure)."""
    path = os.path.join(folder, "flutter.json")
    if not os.path.exists(path):
        cmd = [exe, "flutter", os.path.join(src, "models", "isogai_case_a.toml"), "--out", folder, "-q"]
        for k in keys:
            cmd += ["--set", k]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0 or not os.path.exists(path):
            sys.exit(f"{script}: {folder}: aeromol flutter failed (exit {r.returncode}): "
                     + (r.stdout + r.stderr).strip().splitlines()[-1])
    with open(path) as f:
        return json.load(f)


def member(exe, src, folder, ni, naf, le, te):
    path = os.path.join(folder, "flutter.json")
    keys = COMMON + [f"mesh.ni={ni}", f"mesh.airfoil_points={naf}", f"mesh.leading_edge_surface_step={le:g}",
                     f"mesh.trailing_edge_surface_step={te:g}"]
    for first in ("0.35", "0.2"):
        j = run_flutter(exe, src, folder, keys + [f"flutter.qbar_first={first}"], "surface_points.py")
        if j.get("qbar_flutter") is not None:
            return j
        os.replace(path, path + f".no_onset_from_{first}")
    sys.exit(f"surface_points.py: {folder}: no onset over Qbar 0.2-0.55")


def main():
    exe, src, out = sys.argv[1:4]
    rows = []
    for name, (ni, naf, le, te) in MEMBERS.items():
        j = member(exe, src, os.path.join(out, name), ni, naf, le, te)
        branch = j["modes"][0]
        sigma = dict(zip(branch["qbar"], branch["sigma_over_omega_alpha"]))
        row = {"member": name, "ni": ni, "airfoil_points": naf, "wake_intervals": (ni - naf) // 2,
               "leading_edge_surface_step": le or "default", "trailing_edge_surface_step": te or "default",
               "qbar_flutter": j["qbar_flutter"], "omega_flutter_over_omega_alpha": j["omega_flutter_over_omega_alpha"],
               "sigma1_at_qbar_0.5": sigma.get(0.5), "wall_seconds": j["wall_seconds"]}
        rows.append(row)
        print(f"{name:9s} ni {ni} surface {naf} wake {row['wake_intervals']:3d} steps {le:g}/{te:g}: "
              f"Qbar_f {row['qbar_flutter']:.5f} w_f/w_a {row['omega_flutter_over_omega_alpha']:.5f}", flush=True)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "surface_points.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(9, 4.4))
    ax.barh([r["member"] + f" ({r['airfoil_points']} pts, steps {r['leading_edge_surface_step']}/"
             f"{r['trailing_edge_surface_step']})" for r in rows], [r["qbar_flutter"] for r in rows], color="C0")
    ax.set_xlim(0.3, 0.45)
    ax.set_xlabel("linear flutter Qbar_f")
    ax.grid(alpha=0.3, axis="x")
    ax.tick_params(axis="y", labelsize=7)
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8, 200 chords, curvature-corrected wall: surface and wake points, "
                 "and the surface steps at the edges", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "surface_points.png"), dpi=110)


if __name__ == "__main__":
    main()
