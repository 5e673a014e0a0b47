#!/usr/bin/env python3
"""Verification: the steady lift against the far-field distance, with and without the point vortex.

usage: point_vortex_lift.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ] [--distances 3,5,8,15,50,150]
                            [--mach 0.5] [--alpha 1.25]

NACA 0012 (models/naca0012_steady.toml), by default M 0.5, alpha 1.25 deg on 159x49, the outer
boundary at D chords with the near-wall mesh kept (wall spacing and growth ratio of the 15-chord
mesh; j-lines added, as in far_field.py), once with scheme.far_field = free-stream and once with
point-vortex. Without the vortex the far field imposes zero circulation at a finite distance and
CL(D) approaches its limit as 1/D. Writes OUT_DIR/point_vortex_lift.{csv,json,png}.
Exit 1 unless the point vortex makes CL less dependent on D: its spread over the distances must be
below half of the free stream's."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from far_field import growth_ratio, option  # noqa: E402


def steady(exe, case, out, extra):
    path = os.path.join(out, "summary.json")
    if not os.path.exists(path):
        subprocess.run([exe, "run", case, "-q", "--out", out] + extra, check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        return json.load(f)


def main():
    values = {option(o, None) for o in ("--distances", "--mach", "--alpha")}
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a not in values]
    exe, src, out = args[:3]
    ni, nj = (int(args[3]), int(args[4])) if len(args) > 4 else (159, 49)
    distances = [float(x) for x in option("--distances", "3,5,8,15,50,150").split(",")]
    mach, alpha = float(option("--mach", "0.5")), float(option("--alpha", "1.25"))
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "naca0012_steady.toml")
    spacing = 0.004  # mesh.wall_spacing's default
    ratio = growth_ratio(spacing, nj - 1, 15.0)
    rows = []
    for far_field in ("free-stream", "point-vortex"):
        for d in distances:
            nj_d = round(math.log(1 + d * (ratio - 1) / spacing) / math.log(ratio)) + 1
            s = steady(exe, case, os.path.join(out, f"{far_field}_D{d:g}"),
                       ["--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj_d}", "--set", f"mesh.far_field_chords={d!r}",
                        "--set", f"flow.mach={mach!r}", "--set", f"flow.alpha_deg={alpha!r}",
                        "--set", f"scheme.far_field={far_field}"])
            if not s["converged"]:
                sys.exit(f"{far_field} at D {d:g}: the steady state did not converge")
            rows.append({"far_field": far_field, "far_field_chords": d, "ni": ni, "nj": nj_d, "cl": s["cl"],
                         "cd": s["cd"], "cm": s["cm"], "residual_drop_orders": s["residual_drop_orders"]})
            print(f"{far_field:12s} D {d:6g} nj {nj_d:3d}: CL {s['cl']:.5f} CD {s['cd']:.5f} CM {s['cm']:+.5f}",
                  flush=True)
    spread = {}
    for far_field in ("free-stream", "point-vortex"):
        cl = [r["cl"] for r in rows if r["far_field"] == far_field]
        spread[far_field] = max(cl) - min(cl)
    ok = spread["point-vortex"] < 0.5 * spread["free-stream"]
    summary = {"mesh": [ni, nj], "mach": mach, "alpha_deg": alpha, "rows": rows, "cl_spread": spread,
               "passed": ok}
    with open(os.path.join(out, "point_vortex_lift.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "point_vortex_lift.json"), "w") as f:
        json.dump(summary, f, indent=1)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for far_field, mark in (("free-stream", "o-"), ("point-vortex", "s-")):
        r = [x for x in rows if x["far_field"] == far_field]
        ax.plot([1 / x["far_field_chords"] for x in r], [x["cl"] for x in r], mark,
                label=f"{far_field} (spread {spread[far_field]:.4f})")
    ax.set_xlabel("1 / far-field distance (chords)")
    ax.set_ylabel("CL")
    ax.set_xlim(left=0)
    ax.legend()
    ax.set_title(f"NACA 0012, M {mach:g}, alpha {alpha:g} deg, {ni}x{nj} at 15 chords (near-wall mesh kept)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "point_vortex_lift.png"), dpi=110)
    print(f"CL spread over D = {distances}: free-stream {spread['free-stream']:.5f}, "
          f"point-vortex {spread['point-vortex']:.5f}: {'PASS' if ok else 'FAIL'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
