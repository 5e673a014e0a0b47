#!/usr/bin/env python3
"""Verification: is the resolved case's flutter point converged in the far-field distance? (issue 15 item 6, session 37)

usage: far_field_resolved.py AEROMOL_BIN SOURCE_DIR OUT_DIR [--distances 100,200,300]

`aeromol flutter models/isogai_case_a_resolved.toml` (321 points around, 225 on the airfoil,
first cell 0.004 and 0.001 over the leading edge's 0.1 chord, curvature-corrected wall, van Albada
epsilon 1e-4, outward steps <= 1 chord, iterative path, Qbar 0.35-0.55) with the outer boundary
at each distance D. The model's 200 chords use nj 247; D keeps the near-wall lines by adding one
line per chord (nj = 47 + D) and the sponge in the outer half (scheme.sponge_length = D / 2).
A member whose OUT_DIR/D<D>/flutter.json exists is reused. Writes OUT_DIR/far_field_resolved.{csv,png}.
Exit status 1 if a run fails, 2 if Qbar_f spreads by more than 0.005 over the distances."""
import csv, json, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def sigma_at(modes, qbar):
    m = modes[0]
    for q, s, w in zip(m["qbar"], m["sigma_over_omega_alpha"], m["omega_over_omega_alpha"]):
        if abs(q - qbar) < 1e-9:
            return s, w
    return float("nan"), float("nan")


def main(argv):
    distances = [100.0, 200.0, 300.0]
    if "--distances" in argv:
        at = argv.index("--distances")
        distances = [float(x) for x in argv[at + 1].split(",")]
        argv = argv[:at] + argv[at + 2:]
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 3:
        sys.exit(__doc__)
    aeromol, source, out = args
    os.makedirs(out, exist_ok=True)
    case = os.path.join(source, "models", "isogai_case_a_resolved.toml")
    rows = []
    for d in distances:
        run_dir = os.path.join(out, "D%g" % d)
        result = os.path.join(run_dir, "flutter.json")
        if not os.path.exists(result):
            sets = ["mesh.far_field_chords=%g" % d, "mesh.nj=%d" % (47 + round(d)),
                    "scheme.sponge_length=%g" % (d / 2)]
            cmd = [aeromol, "flutter", case, "--out", run_dir]
            for s in sets:
                cmd += ["--set", s]
            print(" ".join(cmd), flush=True)
            if subprocess.call(cmd) != 0:
                print("far_field_resolved.py: the run at D = %g failed" % d, file=sys.stderr)
                return 1
        j = json.load(open(result))
        s, w = sigma_at(j["modes"], 0.5)
        rows.append({"distance": d, "nj": 47 + round(d), "qbar_flutter": j["qbar_flutter"],
                     "omega_flutter": j["omega_flutter_over_omega_alpha"], "sigma1_qbar_0.5": s,
                     "omega1_qbar_0.5": w, "wall_seconds": j["wall_seconds"]})
    with open(os.path.join(out, "far_field_resolved.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    for r in rows:
        print("D %5g  nj %3d  Qbar_f %.7f  w_f %.7f  sigma1(0.5) %+.6f  w1(0.5) %.6f  (%.0f s)" % (
            r["distance"], r["nj"], r["qbar_flutter"], r["omega_flutter"], r["sigma1_qbar_0.5"],
            r["omega1_qbar_0.5"], r["wall_seconds"]))
    d = [r["distance"] for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(d, [r["qbar_flutter"] for r in rows], "o-", label="linear flutter point")
    spread = max(r["qbar_flutter"] for r in rows) - min(r["qbar_flutter"] for r in rows)
    mid = 0.5 * (max(r["qbar_flutter"] for r in rows) + min(r["qbar_flutter"] for r in rows))
    ax[0].axhspan(mid - 0.0025, mid + 0.0025, color="C0", alpha=0.12, label="item 6's 0.005 band")
    ax[0].set_ylim(mid - 0.01, mid + 0.01)
    ax[0].legend(fontsize=8)
    ax[0].set_xlabel("far-field distance D (chords)")
    ax[0].set_ylabel(r"$\bar Q_f$")
    ax[0].set_title("Qbar_f against D (spread %.5f)" % spread)
    ax[1].plot(d, [r["sigma1_qbar_0.5"] for r in rows], "s-", color="C1")
    ax[1].set_xlabel("far-field distance D (chords)")
    ax[1].set_ylabel(r"$\sigma_1/\omega_\alpha$ at $\bar Q$ 0.5")
    ax[1].set_title("mode 1 damping at Qbar 0.5")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8: resolved case (321 points, 225 on the airfoil, "
                 "epsilon 1e-4), linear flutter against the far-field distance", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "far_field_resolved.png"), dpi=110)
    if spread > 0.005:
        print("far_field_resolved.py: Qbar_f spreads by %.5f over D, more than 0.005" % spread, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
