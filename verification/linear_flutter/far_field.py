#!/usr/bin/env python3
"""Verification: is the linear flutter point converged in the far-field distance? (issue 15 item 6)

usage: far_field.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ] [--distances 15,20,30,50,100]
                    [--far-field free-stream|point-vortex] [--compare OTHER_far_field.csv]
                    [--wake-max-spacing H] [--normal-max-spacing H]
                    [--sponge-fraction F [--sponge-strength S]] [--linear-solver iterative]
                    [--qbar-range FIRST,LAST] [--wall-spacing H0]

Isogai Case A on NACA 0012, M 0.8, `aeromol flutter` with the outer boundary at each distance D
(chords). The near-wall mesh is kept: the wall spacing and the geometric growth ratio of the
NI x NJ mesh at 15 chords are kept, and j-lines are added until the mesh reaches D (the generator
then recomputes the ratio, which changes by less than 0.3 %). One more run keeps NJ at 20 chords
(the issue's measurement: the growth ratio changes instead). The steady states are converged by 8
orders (on 159x49 the 30-chord domain stalls at 8.7 of the default 10; on 81x25 at 15 chords the
last Newton step still reaches 10.4 orders, and the same flutter point).
`--far-field` selects scheme.far_field (the exterior state of the characteristic far field: the
free stream, or the free stream plus the point vortex of the airfoil's lift); `--compare` draws
another run's rows (e.g. the other far field) on the same axes.
`--wake-max-spacing H` keeps the shed wake resolved as D grows: the wake nodes grow from the
trailing-edge step by about 1.2 per cell up to H chords and then stay at H out to the outflow
(mesh.wake_max_spacing), and NI grows with D while the airfoil keeps NI's surface points. Without
it NI is kept, so the wake's last cells grow with D (3.6 chords at 15 chords on 159x49).
`--normal-max-spacing H` keeps the outer field resolved as D grows: the outward steps grow at the
15-chord mesh's ratio up to H chords and then stay at H out to D (mesh.normal_max_spacing), so NJ
grows about as D / H. Without it the outer cells grow with D (3.6 chords at 15 chords, tens of
chords at 100), coarser than the upstream acoustic wavelength at the flutter frequency (about
5 chords), and the outer mesh rather than the distance can decide the flutter point.
`--sponge-fraction F` puts an absorbing layer in the outer F of every domain
(scheme.sponge_length = F D, relaxation rate scheme.sponge_strength = S a_inf/chord at the
boundary, quadratic ramp): it damps the outgoing acoustic waves and the shed wake before they
reach the characteristic far field, which reflects both partly.
`--linear-solver iterative` solves the shifted systems by GMRES with the greedy reduced basis
(flutter.linear_solver), the wing's path: 6-10 times faster on these meshes, the same flutter point
(at 100 chords with the sponge: 0.4561824 against 0.4561824 with the direct path's moments model).
`--wall-spacing H0` sets the first cell's height at the wall (mesh.wall_spacing, default 0.004
chords); the growth ratio of the NI x NJ mesh at 15 chords with the default spacing is kept.
`--qbar-range FIRST,LAST` limits the root locus (flutter.qbar_first/last) to the flutter point's
neighbourhood; Qbar 0.5 must be inside it. On the 300- and 400-chord meshes the greedy basis over
the whole default range 0.1-1.0 did not converge at its ends in 37-49 solves (one GMRES solve
stopped at a relative residual of 0.087); over 0.35-0.55 it needs 27-28.
Writes OUT_DIR/far_field.{csv,json,png}: Qbar_f, omega_f and sigma_1, omega_1 at Qbar 0.5 against D,
and an extrapolation to D -> infinity from the three largest D, assuming an error c D^-p."""
import csv, json, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def growth_ratio(spacing, cells, distance):
    lo, hi = 1.0 + 1e-9, 3.0
    for _ in range(200):
        r = 0.5 * (lo + hi)
        if spacing * (r ** cells - 1) / (r - 1) > distance:
            hi = r
        else:
            lo = r
    return 0.5 * (lo + hi)


def capped_cells(spacing, ratio, distance, cap):
    """Outward cells that grow at `ratio` from `spacing` up to `cap` and then stay at `cap` until
    they reach `distance` (mesh.normal_max_spacing then refits the ratio, which moves little)."""
    total, step, cells = 0.0, spacing, 0
    while step < cap and total + step < distance:
        total += step
        step *= ratio
        cells += 1
    return cells + max(0, math.ceil((distance - total) / cap))


def flutter(exe, case, out, extra):
    path = os.path.join(out, "flutter.json")
    if os.path.exists(path):
        with open(path) as f:
            if "failure" not in json.load(f):
                return flutter_json(path)
    subprocess.run([exe, "flutter", case, "-q", "--out", out] + extra, check=True)
    return flutter_json(path)


def flutter_json(path):
    with open(path) as f:
        return json.load(f)


def at_qbar(summary, mode, qbar):
    m = summary["modes"][mode]
    k = min(range(len(m["qbar"])), key=lambda i: abs(m["qbar"][i] - qbar))
    assert abs(m["qbar"][k] - qbar) < 1e-9, "no root-locus point at Qbar 0.5"
    return m["sigma_over_omega_alpha"][k], m["omega_over_omega_alpha"][k]


MIN_ORDER = 0.5


def extrapolate(d, q):
    """q(D) = q_inf + c D^-p through three points (D ascending): p by bisection."""
    (d1, d2, d3), (q1, q2, q3) = d, q
    f = lambda p: (q1 - q2) * (d2 ** -p - d3 ** -p) - (q2 - q3) * (d1 ** -p - d2 ** -p)
    lo, hi = 0.05, 8.0
    if f(lo) * f(hi) > 0:
        return None, None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    if p < MIN_ORDER:  # an error decaying more slowly than D^-1/2 is no asymptotic range to extrapolate
        return None, p
    c = (q1 - q2) / (d1 ** -p - d2 ** -p)
    return q3 - c * d3 ** -p, p


def trailing_edge_step(airfoil_points):
    """The first wake step of the C-mesh generator: its surface clustering's last step at the
    trailing edge (src/mesh/CMeshGenerator.cpp)."""
    u = 1.0 - 2.0 / (airfoil_points - 1)
    x = 0.8 * 0.5 * (1.0 - math.cos(math.pi * u)) + 0.2 * (1.0 - math.cos(0.5 * math.pi * u))
    return 1.0 - x


def wake_points(airfoil_points, distance, cap, growth=1.2):
    """mesh.ni for a wake that grows by about `growth` per cell from the trailing-edge step to
    `cap` and then covers the rest of `distance` in steps of `cap`."""
    te = trailing_edge_step(airfoil_points)
    grow = math.ceil(math.log(cap / te) / math.log(growth))
    covered = te * (growth ** grow - 1.0) / (growth - 1.0)
    return airfoil_points + 2 * (grow + max(1, math.ceil((distance - covered) / cap)))


def option(name, default):
    if name not in sys.argv:
        return default
    return sys.argv[sys.argv.index(name) + 1]


def main():
    values = {option(o, None) for o in ("--distances", "--far-field", "--compare", "--wake-max-spacing",
                                        "--normal-max-spacing", "--sponge-fraction", "--sponge-strength",
                                        "--linear-solver", "--qbar-range", "--wall-spacing")}
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a not in values]
    distances = [float(x) for x in option("--distances", "15,20,30,50,100").split(",")]
    far_field = option("--far-field", "free-stream")
    compare = option("--compare", None)
    wake_cap = float(option("--wake-max-spacing", "0"))
    normal_cap = float(option("--normal-max-spacing", "0"))
    sponge_fraction = float(option("--sponge-fraction", "0"))
    sponge_strength = float(option("--sponge-strength", "0.5"))
    linear_solver = option("--linear-solver", "auto")
    qbar_range = option("--qbar-range", None)
    exe, src, out = args[:3]
    ni, nj = (int(args[3]), int(args[4])) if len(args) > 4 else (81, 25)
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "isogai_case_a.toml")
    ratio = growth_ratio(0.004, nj - 1, 15.0)  # of NI x NJ with mesh.wall_spacing's default
    spacing = float(option("--wall-spacing", "0.004"))
    airfoil_points = 2 * int(0.35 * ni) + 1  # mesh.airfoil_points' default for NI
    common = ["--set", "flutter.arnoldi_check=false", "--set", "flutter.sensitivities=false",
              "--set", "flutter.classical=false", "--set", "steady.residual_drop=8",
              "--set", "steady.max_iterations=2000", "--set", f"scheme.far_field={far_field}",
              "--set", f"flutter.linear_solver={linear_solver}"]
    if qbar_range:
        first, last = qbar_range.split(",")
        common += ["--set", f"flutter.qbar_first={first}", "--set", f"flutter.qbar_last={last}"]
    runs = []
    for d in distances:
        if normal_cap > 0:
            cells = capped_cells(spacing, ratio, d, normal_cap)
        else:
            cells = round(math.log(1 + d * (ratio - 1) / spacing) / math.log(ratio))
        runs.append(("kept near-wall mesh", d, cells + 1))
    if normal_cap == 0:
        runs.append(("same nj", 20.0, nj))
    rows = []
    for kind, d, nj_d in runs:
        ni_d = wake_points(airfoil_points, d, wake_cap) if wake_cap > 0 else ni
        tag = (f"D{d:g}_nj{nj_d}" + (f"_ni{ni_d}_wake{wake_cap:g}" if wake_cap > 0 else "")
               + (f"_normal{normal_cap:g}" if normal_cap > 0 else "")
               + (f"_sponge{sponge_fraction:g}x{sponge_strength:g}" if sponge_fraction > 0 else "")
               + (f"_{linear_solver}" if linear_solver != "auto" else "")
               + (f"_q{qbar_range.replace(',', '-')}" if qbar_range else "")
               + (f"_wall{spacing:g}" if spacing != 0.004 else ""))
        normal = ["--set", f"mesh.normal_max_spacing={normal_cap!r}"] if normal_cap > 0 else []
        sponge_length = sponge_fraction * d
        if sponge_fraction > 0:
            normal += ["--set", f"scheme.sponge_length={sponge_length!r}", "--set", f"scheme.sponge_strength={sponge_strength!r}"]
        wake = ["--set", f"mesh.airfoil_points={airfoil_points}", "--set", f"mesh.wake_max_spacing={wake_cap!r}"]
        if spacing != 0.004:
            normal += ["--set", f"mesh.wall_spacing={spacing!r}"]
        s = flutter(exe, case, os.path.join(out, tag),
                    common + ["--set", f"mesh.ni={ni_d}", "--set", f"mesh.nj={nj_d}",
                              "--set", f"mesh.far_field_chords={d!r}"] + (wake if wake_cap > 0 else []) + normal)
        s1, w1 = at_qbar(s, 0, 0.5)
        rows.append({"kind": kind, "far_field": far_field, "far_field_chords": d, "ni": ni_d, "nj": nj_d,
                     "wake_max_spacing": wake_cap, "normal_max_spacing": normal_cap,
                     "sponge_length": sponge_length, "sponge_strength": sponge_strength if sponge_fraction > 0 else 0.0,
                     "cells": s["mesh"]["cells"], "linear_solver": s.get("statistics", {}).get("linear_solver"),
                     "qbar_flutter": s["qbar_flutter"], "omega_flutter_over_omega_alpha": s["omega_flutter_over_omega_alpha"],
                     "sigma1_at_qbar_0.5": s1, "omega1_at_qbar_0.5": w1, "wall_seconds": s["wall_seconds"]})
        r = rows[-1]
        num = lambda v: "none" if v is None else f"{v:.5f}"  # no onset in the root locus' range
        print(f"{kind:20s} D {d:5g} ni {ni_d:3d} nj {nj_d:3d}: Qbar_f {num(r['qbar_flutter'])} w_f/w_a {num(r['omega_flutter_over_omega_alpha'])}"
              f" | Qbar 0.5: sigma1/w_a {s1:+.5f} w1/w_a {w1:.5f} ({r['wall_seconds']:.0f} s)", flush=True)
    kept = [r for r in rows if r["kind"] == "kept near-wall mesh"]
    summary = {"mesh": [ni, nj], "far_field": far_field, "growth_ratio": ratio, "wake_max_spacing": wake_cap,
               "normal_max_spacing": normal_cap, "sponge_fraction": sponge_fraction,
               "sponge_strength": sponge_strength if sponge_fraction > 0 else 0.0,
               "rows": rows}
    if len(kept) >= 3:
        d3 = [r["far_field_chords"] for r in kept[-3:]]
        for key in ("qbar_flutter", "sigma1_at_qbar_0.5"):
            q_inf, p = extrapolate(d3, [r[key] for r in kept[-3:]])
            summary[f"{key}_extrapolated"] = {"value": q_inf, "order": p, "from_distances": d3}
            if q_inf is not None:
                print(f"{key}: D -> infinity {q_inf:.5f} (error ~ D^-{p:.2f} from D = {d3})")
            elif p is not None:
                print(f"{key}: the power law through D = {d3} has order {p:.2f} < {MIN_ORDER} "
                      "(not in an asymptotic range), no extrapolation")
            else:
                print(f"{key}: no power law c D^-p fits D = {d3} (not in an asymptotic range), no extrapolation")
    with open(os.path.join(out, "far_field.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "far_field.json"), "w") as f:
        json.dump(summary, f, indent=1)
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.6))
    x = [1.0 / r["far_field_chords"] for r in kept]
    wake_label = lambda cap: f", wake steps <= {cap:g}" if cap > 0 else ", geometric wake"
    normal_label = lambda cap: f", outward steps <= {cap:g}" if cap > 0 else ""
    sponge_label = lambda frac, sig: f", sponge outer {frac:g} D, sigma {sig:g}" if frac > 0 else ""
    own = (f"{far_field}{wake_label(wake_cap)}{normal_label(normal_cap)}{sponge_label(sponge_fraction, sponge_strength)}"
           + (f", {linear_solver} solves" if linear_solver != "auto" else ""))
    ax[0].plot(x, [r["qbar_flutter"] for r in kept], "o-", label=f"{own}: near-wall mesh kept (j-lines added)")
    ax[1].plot(x, [r["sigma1_at_qbar_0.5"] for r in kept], "o-", label=f"{own}: near-wall mesh kept")
    same = [r for r in rows if r["kind"] == "same nj"]
    for a, key in ((ax[0], "qbar_flutter"), (ax[1], "sigma1_at_qbar_0.5")):
        if same:
            a.plot([1 / r["far_field_chords"] for r in same], [r[key] for r in same], "s", label=f"{own}: nj {nj} kept")
    if compare:
        with open(compare) as f:
            other = [r for r in csv.DictReader(f) if r["kind"] == "kept near-wall mesh"]
        def other_sponge(r):
            length, d = float(r.get("sponge_length") or 0), float(r["far_field_chords"])
            return sponge_label(length / d, float(r.get("sponge_strength") or 0)) if length > 0 else ""
        name = (other[0].get("far_field", "free-stream") + wake_label(float(other[0].get("wake_max_spacing") or 0))
                + normal_label(float(other[0].get("normal_max_spacing") or 0)) + other_sponge(other[0])
                if other else "other")
        xo = [1.0 / float(r["far_field_chords"]) for r in other]
        ax[0].plot(xo, [float(r["qbar_flutter"]) for r in other], "^--", color="gray", label=f"{name}: near-wall mesh kept")
        ax[1].plot(xo, [float(r["sigma1_at_qbar_0.5"]) for r in other], "^--", color="gray", label=f"{name}")
    q_inf = summary.get("qbar_flutter_extrapolated", {}).get("value")
    if q_inf is not None:
        ax[0].plot([0], [q_inf], "r*", ms=12, label=f"extrapolated {q_inf:.4f}")
    ax[0].set_xlabel("1 / far-field distance (chords)")
    ax[0].set_ylabel("linear flutter Qbar_f")
    ax[1].set_xlabel("1 / far-field distance (chords)")
    ax[1].set_ylabel("sigma_1 / omega_alpha at Qbar 0.5")
    ax[1].axhline(0, color="k", lw=0.5)
    for a in ax:
        a.set_xlim(left=0)
        a.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    wake_note = (f", wake steps <= {wake_cap:g} chord" if wake_cap > 0 else "") + \
        (f", outward steps <= {normal_cap:g} chord" if normal_cap > 0 else "") + \
        (f", sponge layer in the outer {sponge_fraction:g} D" if sponge_fraction > 0 else "")
    fig.suptitle(f"Isogai Case A, NACA 0012, M 0.8: linear flutter vs far-field distance\n"
                 f"{ni}x{nj} at 15 chords{wake_note}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "far_field.png"), dpi=110)


if __name__ == "__main__":
    main()
