#!/usr/bin/env python3
"""Verification: the linear flutter point against the leading edge's first cells, with the mirror
and the curvature-corrected slip wall (issue 15 item 6, sessions 32-33).

usage: leading_edge.py AEROMOL_BIN SOURCE_DIR OUT_DIR [--ni 159,321] [--walls mirror,curvature-corrected]

Isogai Case A on NACA 0012, M 0.8, the far field at 200 chords (outward steps <= 1 chord, sponge
in the outer 100 chords, iterative path), Qbar 0.35-0.55, first cell 0.004 chord on the airfoil
except over its first 0.1 chord (mesh.leading_edge_spacing 0.004, 0.002, 0.001, 0.0005 with nj
242, 242, 247, 252, so the growth ratio stays that of the base mesh). For every wall condition and
chordwise size ni: Q_f and omega_f of `aeromol flutter`, and of the steady flow on the same mesh
(`aeromol run models/naca0012_steady.toml`) the entropy error s/s_inf - 1 of the upper surface's
first cell at x 0.1 and 0.3 (an exact solution has none ahead of the shock), c_d. A member whose
OUT_DIR/WALL/niNI_leLE/flutter.json exists with the same keys is reused. Writes
OUT_DIR/leading_edge.{csv,json,png}: per wall and ni the spread max - min of Q_f over the family.
Exit status 1 if a run fails."""
import csv, json, os, re, subprocess, sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

LEADING_EDGE = [0.004, 0.002, 0.001, 0.0005]
NJ = {0.004: 242, 0.002: 242, 0.001: 247, 0.0005: 252}
COMMON = ["mesh.far_field_chords=200.0", "mesh.normal_max_spacing=1.0", "mesh.wall_spacing=0.004",
          "scheme.sponge_length=100.0", "scheme.sponge_strength=0.5", "scheme.far_field=free-stream"]
FLUTTER = ["flutter.arnoldi_check=false", "flutter.sensitivities=false", "flutter.classical=false",
           "steady.residual_drop=8", "steady.max_iterations=2000", "flutter.linear_solver=iterative",
           "flutter.qbar_first=0.35", "flutter.qbar_last=0.55"]


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def sets(keys):
    out = []
    for k in keys:
        out += ["--set", k]
    return out


def matches(case, ni, nj, le, wall):
    """Whether an existing run's case is this member (older runs have no wall_condition: mirror;
    leading_edge_spacing 0 or absent is the wall spacing's 0.004)."""
    m, s = case["mesh"], case["scheme"]
    le_run = m.get("leading_edge_spacing") or 0.004
    return (m["ni"] == ni and m["nj"] == nj and abs(le_run - le) < 1e-12 and s.get("wall_condition", "mirror") == wall
            and abs(m["far_field_chords"] - 200.0) < 1e-9 and abs(m["wall_spacing"] - 0.004) < 1e-12)


def flutter_member(exe, src, folder, ni, nj, le, wall):
    path = os.path.join(folder, "flutter.json")
    if os.path.exists(path):
        with open(path) as f:
            j = json.load(f)
        if matches(j["case"], ni, nj, le, wall) and j.get("qbar_flutter") is not None:
            return j
    mesh = [f"mesh.ni={ni}", f"mesh.nj={nj}", f"mesh.leading_edge_spacing={le:g}", f"scheme.wall_condition={wall}"]
    r = subprocess.run([exe, "flutter", os.path.join(src, "models", "isogai_case_a.toml"), "--out", folder, "-q"]
                       + sets(COMMON + FLUTTER + mesh), capture_output=True, text=True)
    if r.returncode != 0 or not os.path.exists(path):
        sys.exit(f"leading_edge.py: {wall}, ni {ni}, leading edge {le:g}: aeromol flutter failed (exit {r.returncode}): "
                 + (r.stdout + r.stderr).strip().splitlines()[-1])
    with open(path) as f:
        return json.load(f)


def vts_arrays(path):
    txt = open(path).read()
    ext = [int(v) for v in re.search(r'WholeExtent="([^"]+)"', txt).group(1).split()]
    arrays = {}
    for m in re.finditer(r"<DataArray([^>]*)>(.*?)</DataArray>", txt, re.S):
        name = re.search(r'Name="(\w+)"', m.group(1))
        arrays[name.group(1) if name else "points"] = np.array(m.group(2).split(), float)
    return ext, arrays


def steady_member(exe, src, folder, ni, nj, le, wall):
    """Entropy error of the upper surface's first cells at x 0.1 and 0.3, and c_d, of the steady flow."""
    mesh = [f"mesh.ni={ni}", f"mesh.nj={nj}", f"mesh.leading_edge_spacing={le:g}", f"scheme.wall_condition={wall}"]
    if not os.path.exists(os.path.join(folder, "flow.vts")):
        r = subprocess.run([exe, "run", os.path.join(src, "models", "naca0012_steady.toml"), "--out", folder, "-q"]
                           + sets(COMMON + ["steady.residual_drop=10"] + mesh), capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"leading_edge.py: steady {wall}, ni {ni}, leading edge {le:g} failed (exit {r.returncode})")
    with open(os.path.join(folder, "summary.json")) as f:
        cd = json.load(f)["cd"]
    ext, a = vts_arrays(os.path.join(folder, "flow.vts"))
    nci, ncj = ext[1], ext[3]
    rho, p = a["density"].reshape(ncj, nci), a["pressure"].reshape(ncj, nci)
    P = a["points"].reshape(ncj + 1, nci + 1, 3)
    xc = 0.25 * (P[0, :-1, 0] + P[1, :-1, 0] + P[0, 1:, 0] + P[1, 1:, 0])
    yc = 0.25 * (P[0, :-1, 1] + P[1, :-1, 1] + P[0, 1:, 1] + P[1, 1:, 1])
    s = p[0] / rho[0] ** 1.4 * 1.4 - 1.0  # rho_inf 1, p_inf 1/gamma
    upper = np.where((yc > 0) & (xc < 1.0))[0]
    at = lambda x: float(s[upper[np.argmin(abs(xc[upper] - x))]])
    return {"entropy_x0.1": at(0.1), "entropy_x0.3": at(0.3), "cd": cd}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a not in (option("--ni", None), option("--walls", None))]
    exe, src, out = args[:3]
    nis = [int(v) for v in option("--ni", "159,321").split(",")]
    walls = option("--walls", "mirror,curvature-corrected").split(",")
    rows, spread = [], {}
    for wall in walls:
        for ni in nis:
            q = []
            for le in LEADING_EDGE:
                nj = NJ[le]
                name = f"ni{ni}_le{le:g}"
                j = flutter_member(exe, src, os.path.join(out, wall, name), ni, nj, le, wall)
                st = steady_member(exe, src, os.path.join(out, wall, "steady_" + name), ni, nj, le, wall)
                row = {"wall_condition": wall, "ni": ni, "nj": nj, "leading_edge_spacing": le,
                       "qbar_flutter": j["qbar_flutter"], "omega_flutter_over_omega_alpha": j["omega_flutter_over_omega_alpha"],
                       "wall_seconds": j["wall_seconds"], **st}
                rows.append(row)
                q.append(j["qbar_flutter"])
                print(f"{wall:20s} ni {ni} leading edge {le:<6g}: Qbar_f {row['qbar_flutter']:.5f} "
                      f"w_f/w_a {row['omega_flutter_over_omega_alpha']:.5f}  entropy x0.3 {st['entropy_x0.3']:.5f} "
                      f"cd {st['cd']:.6f}", flush=True)
            spread[f"{wall} ni {ni}"] = max(q) - min(q)
            print(f"{wall} ni {ni}: spread of Qbar_f over the family {max(q) - min(q):.5f}", flush=True)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "leading_edge.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "leading_edge.json"), "w") as f:
        json.dump({"rows": rows, "spread": spread}, f, indent=1)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.4))
    for wall, style in zip(walls, ["o--", "s-"]):
        for ni, colour in zip(nis, ["C0", "C1", "C2"]):
            r = [x for x in rows if x["wall_condition"] == wall and x["ni"] == ni]
            le = [x["leading_edge_spacing"] for x in r]
            ax[0].semilogx(le, [x["qbar_flutter"] for x in r], style, color=colour, label=f"{wall}, ni {ni}")
            ax[1].semilogx(le, [x["entropy_x0.3"] for x in r], style, color=colour, label=f"{wall}, ni {ni}")
    ax[0].set_ylabel("linear flutter Qbar_f")
    ax[1].set_ylabel("entropy error s/s_inf - 1, first cell at x 0.3 (upper)")
    for a in ax:
        a.set_xlabel("first cell height over the leading edge's 0.1 chord")
        a.invert_xaxis()
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8, 200 chords: the leading edge's first cells, mirror against "
                 "curvature-corrected wall", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "leading_edge.png"), dpi=110)


if __name__ == "__main__":
    main()
