#!/usr/bin/env python3
"""Verification: which mesh direction moves the linear flutter point on the 200-chord domain? (issue 15 item 6)

usage: separated_refinement.py AEROMOL_BIN SOURCE_DIR OUT_DIR [--families ni,nj,outer,wall]

Isogai Case A on NACA 0012, M 0.8, the far field at 200 chords with the sponge layer in its
outer half and the iterative path (far_field.py ... --distances 200 --sponge-fraction 0.5
--linear-solver iterative, Qbar 0.1-1.0). The nested coarsenings of session 31 changed the wall
spacing, the growth ratio, the outward steps and the chordwise points together and moved Q_f
non-monotonically; here one of them changes at a time, from the base mesh (ni 159, the growth
ratio of 159x49 at 15 chords, outward steps <= 1 chord, nj 237):
- ni:    ni 81, 159, 321 (the airfoil's points and the geometric wake's intervals with it: 12,
         24, 48 per side), the normal distribution kept;
- nj:    the growth ratio of NI x 25, x 49, x 97 at 15 chords (wall spacing 0.004 kept), ni 159;
- outer: outward steps capped at 2, 1, 0.5 chords (mesh.normal_max_spacing), the rest kept;
- wall:  the first cell at the wall 0.008, 0.004, 0.002 chords (mesh.wall_spacing), the
         growth ratio kept (so nj grows by about 5 lines per halving, and only the cells within
         a few hundredths of a chord of the wall change; at 0.001 the iterative solves needed
         600 GMRES iterations each and the run was stopped after 26 solves in 31 min).
Each point is one far_field.py run in OUT_DIR/ni{NI}_nj{NJ}_cap{H}[_wall{H0}] (an existing result
is reused), over Qbar 0.1-1.0; where that finds no onset or fails, over Qbar 0.35-0.55 instead
(the row says which): with outward steps of 0.5 chord the greedy root locus over the whole range
started on a weakly damped fluid eigenvalue and found no onset (docs/linear-flutter.md). Writes OUT_DIR/separated_refinement.{csv,json,png}: Q_f, omega_f and sigma_1 at Qbar 0.5
per family, the change between its two finest members, and a Richardson estimate (ratio 2)
from its three finest where they converge monotonically."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

BASE = {"ni": 159, "nj": 49, "cap": 1.0, "wall": 0.004}
FAMILIES = {"ni": ("ni", [81, 159, 321], "chordwise points ni (wake intervals 12 / 24 / 48)"),
            "nj": ("nj", [25, 49, 97], "normal distribution: growth ratio of NI x NJ at 15 chords"),
            "outer": ("cap", [2.0, 1.0, 0.5], "outward step cap (chords)"),
            "wall": ("wall", [0.008, 0.004, 0.002], "wall spacing (chords), growth ratio kept")}


def option(name, default):
    if name not in sys.argv:
        return default
    return sys.argv[sys.argv.index(name) + 1]


NARROW = "0.35,0.55"  # the flutter point's neighbourhood on every mesh of this study


def far_field_run(exe, src, folder, ni, nj, cap, wall, qbar_range=None):
    """far_field.py's one-distance run in `folder`: its row, or None if it failed or found no onset."""
    summary = os.path.join(folder, "far_field.json")
    if not os.path.exists(summary):
        subprocess.run([sys.executable, os.path.join(src, "verification", "linear_flutter", "far_field.py"), exe, src,
                        folder, str(ni), str(nj), "--distances", "200", "--normal-max-spacing", f"{cap:g}",
                        "--sponge-fraction", "0.5", "--linear-solver", "iterative", "--wall-spacing", f"{wall:g}"]
                       + (["--qbar-range", qbar_range] if qbar_range else []))
    if not os.path.exists(summary):
        return None
    with open(summary) as f:
        row = json.load(f)["rows"][0]
    return row if row["qbar_flutter"] is not None else None


def run(exe, src, out, ni, nj, cap, wall):
    """The member's row over Qbar 0.1-1.0; where that finds no onset or fails (on the resolved outer
    mesh the greedy root locus started on a fluid eigenvalue, docs/linear-flutter.md), over the
    narrow range NARROW instead, marked so."""
    folder = os.path.join(out, f"ni{ni}_nj{nj}_cap{cap:g}" + (f"_wall{wall:g}" if wall != BASE["wall"] else ""))
    row, qbar_range = far_field_run(exe, src, folder, ni, nj, cap, wall), "0.1-1"
    if row is None:
        row, qbar_range = far_field_run(exe, src, folder + "_q" + NARROW.replace(",", "-"), ni, nj, cap, wall, NARROW), NARROW
    if row is None:
        sys.exit(f"separated_refinement.py: ni {ni}, ratio of x{nj}, outward <= {cap:g}, wall {wall:g}: no flutter point "
                 f"over Qbar 0.1-1 or {NARROW}")
    row.update({"base_nj": nj, "cap": cap, "wall_spacing": wall, "qbar_range": qbar_range})
    return row


def richardson(values):
    """q_h = q + c h^p through the three finest members refined by 2 (coarse to fine): (q, p), or
    None if the changes do not shrink monotonically."""
    d1, d2 = values[-2] - values[-3], values[-1] - values[-2]
    if d1 == 0 or d2 == 0 or d1 * d2 < 0 or abs(d2) >= abs(d1):
        return None
    p = math.log(abs(d1 / d2)) / math.log(2.0)
    if p < 0.5:  # changes shrinking more slowly than h^1/2: no asymptotic range to extrapolate
        return None
    return values[-1] + d2 / (2.0 ** p - 1.0), p


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a != option("--families", None)]
    exe, src, out = args[:3]
    families = option("--families", "ni,nj,outer,wall").split(",")
    os.makedirs(out, exist_ok=True)
    rows, summary = [], {"far_field_chords": 200, "sponge_fraction": 0.5, "base": BASE, "families": {}}
    for fam in families:
        key, values, label = FAMILIES[fam]
        members = []
        for v in values:
            p = dict(BASE)
            p[key] = v
            r = run(exe, src, out, p["ni"], p["nj"], p["cap"], p["wall"])
            r["family"] = fam
            members.append(r)
            rows.append(r)
            print(f"{fam:6s} ni {r['ni']:3d} nj {r['nj']:3d} (ratio of x{p['nj']}) outward <= {p['cap']:g} "
                  f"wall {p['wall']:g}: "
                  f"Qbar_f {r['qbar_flutter']:.5f} w_f/w_a {r['omega_flutter_over_omega_alpha']:.5f} "
                  f"sigma1(0.5) {r['sigma1_at_qbar_0.5']:+.5f} ({r['cells']} cells, {r['wall_seconds']:.0f} s, "
                  f"Qbar {r['qbar_range']})", flush=True)
        q = [m["qbar_flutter"] for m in members]
        est = richardson(q)
        summary["families"][fam] = {"label": label, "values": values, "qbar_flutter": q,
                                    "omega_flutter": [m["omega_flutter_over_omega_alpha"] for m in members],
                                    "sigma1_at_qbar_0.5": [m["sigma1_at_qbar_0.5"] for m in members],
                                    "finest_change": q[-1] - q[-2],
                                    "richardson": {"value": est[0], "order": est[1]} if est else None}
        print(f"{fam}: change between the two finest {q[-1] - q[-2]:+.5f}"
              + (f", Richardson {est[0]:.5f} (order {est[1]:.2f})" if est else ", not in an asymptotic range (not monotone, or order < 0.5): no Richardson estimate"))
    with open(os.path.join(out, "separated_refinement.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["family"] + [k for k in rows[0] if k != "family"])
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "separated_refinement.json"), "w") as f:
        json.dump(summary, f, indent=1)
    fig, ax = plt.subplots(1, len(families), figsize=(5.2 * len(families), 4.6), sharey=True, squeeze=False)
    for a, fam in zip(ax[0], families):
        s = summary["families"][fam]
        x = list(range(len(s["values"])))
        a.plot(x, s["qbar_flutter"], "o-")
        for k, v in enumerate(s["qbar_flutter"]):
            a.annotate(f"{v:.4f}", (k, v), textcoords="offset points", xytext=(4, 6), fontsize=8)
        a.set_xticks(x)
        a.set_xticklabels([f"{v:g}" for v in s["values"]])
        a.set_xlabel(s["label"], fontsize=8)
        base = [m for m in rows if m["family"] == fam][1]["qbar_flutter"]
        a.axhspan(base - 0.005, base + 0.005, color="0.9", label="base +- 0.005")
        if s["richardson"]:
            a.axhline(s["richardson"]["value"], color="r", ls="--", lw=0.8,
                      label=f"Richardson {s['richardson']['value']:.4f}")
        a.legend(fontsize=7)
        a.set_title(f"{fam}: finest change {s['finest_change']:+.4f}", fontsize=9)
    ax[0][0].set_ylabel("linear flutter Qbar_f")
    fig.suptitle("Isogai Case A, NACA 0012, M 0.8, far field at 200 chords (sponge outer 100): one mesh direction "
                 "refined at a time (base 159, ratio of x49, outward <= 1, wall 0.004)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "separated_refinement.png"), dpi=110)


if __name__ == "__main__":
    main()
