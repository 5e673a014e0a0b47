#!/usr/bin/env python3
"""AGARD 445.6 on the coarse mesh: the paper's STM scheme against monolithic ARK3 IMEX, side by side.

Usage: coupling.py AEROMOL PROJECT_DIR OUT_DIR [--stm DIR] [--imex DIR] [--run]

Reads two sweeps over Q/Q_exp (default: the committed results verification/wing/reference/
coarse_sweep (STM) and coarse_sweep_imex (monolithic IMEX): models/agard445_6_coarse.toml,
97x17x21, dt 0.3, Q = 0.9, 1.0, 1.1 Q_exp, 120 c_r/a_inf each). With --run it first runs both
sweeps into OUT_DIR (about 20 min per IMEX point and 10 per STM point on one core).

Identifies every q1 history with the same two-mode fit from tau = 5 and prints, per scheme, the
dominant damping and frequency at each Q and the flutter Q/Q_exp by quadratic interpolation, and
the differences between the schemes. Writes coupling.png: q1(t) of both schemes at each Q and the
damping against Q. Checks: every fit leaves a relative residual below 1 %, each scheme brackets its
flutter point, the dominant frequencies of the two schemes agree within 1 % (the scheme moves
the damping, not the frequency, in 2-D: docs/verification.md), and at Q = Q_exp third-order IMEX
changes less than STM when dt halves (committed runs at dt 0.15 in reference/dt_study). Exit
status 1 if a check fails.
"""
import json
import os
import subprocess
import sys

import numpy as np

from common import identify, parse_args


def flutter(qs, sigmas):
    """Quadratic through the three points, its root inside their range (or None)."""
    c = np.polyfit(qs, sigmas, 2)
    roots = [r.real for r in np.roots(c) if abs(r.imag) < 1e-12 and min(qs) <= r.real <= max(qs)]
    return roots[0] if len(roots) == 1 else None


def main():
    aeromol, project, out, opts, on = parse_args(sys.argv[1:], ("--stm", "--imex"), ("--run",))
    do_run = on["--run"]
    ref = os.path.join(project, "verification", "wing", "reference")
    sweeps = {"stm": opts.get("--stm", os.path.join(ref, "coarse_sweep")),
              "monolithic-imex": opts.get("--imex", os.path.join(ref, "coarse_sweep_imex"))}
    if do_run:
        case = os.path.join(project, "models", "agard445_6_coarse.toml")
        for scheme in sweeps:
            sweeps[scheme] = os.path.join(out, scheme)
            subprocess.run([aeromol, "sweep", case, "--q-ratio", "0.9,1.0,1.1", "--out", sweeps[scheme], "--set",
                            "aeroelastic.duration=120", "--set", f"coupling.scheme={scheme}"], check=False)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    failures = []
    results = {}
    for scheme, d in sweeps.items():
        pts = json.load(open(os.path.join(d, "sweep.json")))["points"]
        rows = []
        for p in pts:
            run = os.path.join(d, os.path.basename(p["directory"]))
            fit = identify(aeromol, os.path.join(run, "history.csv"))
            m = fit["modes"][0]
            if fit["relative_residual"] > 0.01:
                failures.append(f"{scheme} Q {p['q_ratio']}: fit residual {fit['relative_residual']:.3f}")
            rows.append((p["q_ratio"], m["sigma_over_omega_alpha"], m["omega_over_omega_alpha"],
                         fit["relative_residual"], run))
        rows.sort()
        qs = [r[0] for r in rows]
        qf = flutter(qs, [r[1] for r in rows])
        if qf is None:
            failures.append(f"{scheme}: no single flutter crossing within Q = {min(qs)}..{max(qs)}")
        wf = float(np.interp(qf, qs, [r[2] for r in rows])) if qf is not None else float("nan")
        results[scheme] = {"rows": rows, "q_flutter": qf, "omega_flutter": wf}
        print(f"{scheme}:")
        for q, s, w, res, _ in rows:
            print(f"  Q = {q:.2f} Q_exp: sigma/w_a {s:+.5f}, w/w_a {w:.4f}, fit residual {res:.1e}")
        if qf is not None:
            print(f"  flutter Q/Q_exp = {qf:.4f}, w_f/w_a = {wf:.4f} (experiment 1, 0.4225; paper 0.92)")
    a, b = results["stm"], results["monolithic-imex"]
    for (q, s1, w1, *_), (_, s2, w2, *_) in zip(a["rows"], b["rows"]):
        dw = abs(w2 / w1 - 1)
        print(f"Q = {q:.2f}: IMEX - STM: sigma/w_a {s2 - s1:+.5f}, w {100 * (w2 / w1 - 1):+.3f} %")
        if dw > 0.01:
            failures.append(f"Q {q}: the schemes' frequencies differ by {100 * dw:.2f} %")
    if a["q_flutter"] is not None and b["q_flutter"] is not None:
        print(f"flutter Q/Q_exp: STM {a['q_flutter']:.4f}, IMEX {b['q_flutter']:.4f}, "
              f"difference {b['q_flutter'] - a['q_flutter']:+.4f}")
    # The time-step study at Q = Q_exp (committed runs at dt 0.15): each scheme's change on halving
    # dt. Third-order IMEX must change less than the second-order STM.
    dt_dir = os.path.join(ref, "dt_study")
    if os.path.isdir(dt_dir):
        change = {}
        for scheme, name in (("stm", "stm_dt0.15"), ("monolithic-imex", "imex_dt0.15")):
            fine = identify(aeromol, os.path.join(dt_dir, name, "history.csv"))["modes"][0]
            coarse = [r for r in results[scheme]["rows"] if abs(r[0] - 1.0) < 1e-9][0]
            change[scheme] = fine["sigma_over_omega_alpha"] - coarse[1]
            print(f"{scheme} at Q_exp: sigma/w_a {coarse[1]:+.6f} at dt 0.3, {fine['sigma_over_omega_alpha']:+.6f} "
                  f"at dt 0.15 (change {change[scheme]:+.2e})")
        if not abs(change["monolithic-imex"]) < abs(change["stm"]):
            failures.append("IMEX changes more than STM when dt halves")
    n = len(a["rows"])
    fig, axes = plt.subplots(n + 1, 1, figsize=(9, 2.6 * (n + 1)))
    for k in range(n):
        ax = axes[k]
        for scheme, style in (("stm", "k-"), ("monolithic-imex", "r--")):
            q, *_, run = results[scheme]["rows"][k]
            h = np.genfromtxt(os.path.join(run, "history.csv"), delimiter=",", names=True)
            ax.plot(h["tau"], h["q1"], style, lw=1.0, label=f"{scheme}")
        ax.set_title(f"AGARD 445.6, 97x17x21, dt 0.3: q1 at Q = {q:.2f} Q_exp")
        ax.set_xlabel("tau = omega_alpha t")
        ax.legend(fontsize=8)
    ax = axes[n]
    for scheme, style in (("stm", "ko-"), ("monolithic-imex", "rs--")):
        r = results[scheme]
        label = scheme + (f": flutter {r['q_flutter']:.3f} Q_exp" if r["q_flutter"] is not None else "")
        ax.plot([x[0] for x in r["rows"]], [x[1] for x in r["rows"]], style, label=label)
        if r["q_flutter"] is not None:
            ax.axvline(r["q_flutter"], color=style[0], ls=":", lw=0.8)
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel("Q / Q_exp")
    ax.set_ylabel("dominant sigma / omega_alpha")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "coupling.png"), dpi=120)
    plt.close(fig)
    for x in failures:
        print("FAIL:", x)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
