#!/usr/bin/env python3
"""AGARD 445.6 transients and flutter from a sweep over Q/Q_exp (paper Figs. 13 and 14).

Usage: transients.py AEROMOL PROJECT_DIR OUT_DIR [--sweep DIR] [--run] [--coarsening N]

Without --run it reads the sweep directory DIR (default: the committed coarse-mesh result,
verification/wing/reference/coarse_sweep: models/agard445_6_coarse.toml, 97x17x21, STM, dt 0.3,
Q = 0.9, 1.0, 1.1 Q_exp, 120 c_r/a_inf each; about 30 min per point on one core with the
complex-step products it was run with, about 10 min with the default difference products). With --run it
first runs `aeromol sweep CASE --q-ratio 0.9,1.0,1.1` into OUT_DIR/sweep (CASE: the coarse model,
or models/agard445_6.toml, the paper's mesh, with --coarsening 1).

For each Q: q1(t) with its two-mode fit (eq. 9, from tau = 5; Fig. 13) and the two component modes
(Fig. 14); then the dominant damping against Q, the flutter Q/Q_exp by quadratic interpolation, V*
and omega_f/omega_alpha against the experiment (V* 0.3700, omega_f/omega_alpha 0.4225) and the paper
(0.92 Q_exp). Checks: every fit leaves a relative residual below 1 %, and the flutter point is
bracketed. The comparison with the experiment is printed, not checked: on the coarse mesh it is not
the issue's target. Exit status 1 if a check fails.
"""
import json
import os
import subprocess
import sys

import numpy as np

from common import identify, parse_args

V_EXP, W_EXP = 0.3700, 0.4225


def main():
    aeromol, project, out, opts, on = parse_args(sys.argv[1:], ("--sweep", "--coarsening"), ("--run",))
    do_run = on["--run"]
    sweep = opts.get("--sweep", os.path.join(project, "verification", "wing", "reference", "coarse_sweep"))
    if do_run:
        sweep = os.path.join(out, "sweep")
        fine = opts.get("--coarsening") == "1"
        case = os.path.join(project, "models", "agard445_6.toml" if fine else "agard445_6_coarse.toml")
        subprocess.run([aeromol, "sweep", case, "--q-ratio", "0.9,1.0,1.1", "--out", sweep,
                        "--set", "aeroelastic.duration=120"], check=False)
    s = json.load(open(os.path.join(sweep, "sweep.json")))
    failures = []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pts = s["points"]
    fig, axes = plt.subplots(len(pts), 2, figsize=(12, 3.2 * len(pts)), squeeze=False)
    for row, p in enumerate(pts):
        d = os.path.join(sweep, os.path.basename(p["directory"]))
        h = np.genfromtxt(os.path.join(d, "history.csv"), delimiter=",", names=True)
        fit = identify(aeromol, os.path.join(d, "history.csv"))
        tau, q = h["tau"], h["q1"]
        win = tau >= fit["from_tau"]
        # The fit's amplitudes again by least squares on its poles, so the curves need no convention.
        cols = [np.ones(win.sum())]
        for m in fit["modes"]:
            e = np.exp(m["sigma_over_omega_alpha"] * tau[win])
            cols += [e * np.cos(m["omega_over_omega_alpha"] * tau[win]), e * np.sin(m["omega_over_omega_alpha"] * tau[win])]
        X = np.array(cols).T
        c, *_ = np.linalg.lstsq(X, q[win], rcond=None)
        resid = fit["relative_residual"]
        label = f"Q = {p['q_ratio']:.2f} Q_exp (V* = {p['speed_index']:.4f})"
        print(f"{label}: " + "; ".join(f"sigma/w_a {m['sigma_over_omega_alpha']:+.5f}, w/w_a "
                                          f"{m['omega_over_omega_alpha']:.4f}" for m in fit["modes"])
              + f"; fit residual {resid:.2e}")
        if resid > 0.01:
            failures.append(f"{label}: fit residual {resid:.3f}")
        a = axes[row][0]
        a.plot(tau, q, "k-", lw=1.2, label="q1, CFD")
        a.plot(tau[win], X @ c, "r--", lw=1.0, label="two-mode fit")
        a.set_title(label)
        a.set_xlabel("tau = omega_alpha t")
        a.set_ylabel("q1")
        a.legend(fontsize=8)
        b = axes[row][1]
        for j, m in enumerate(fit["modes"]):
            comp = X[:, 1 + 2 * j:3 + 2 * j] @ c[1 + 2 * j:3 + 2 * j]
            b.plot(tau[win], comp, lw=1.0, label=f"mode {j + 1}: sigma/w_a {m['sigma_over_omega_alpha']:+.4f}, "
                                                 f"w/w_a {m['omega_over_omega_alpha']:.3f}")
        b.set_xlabel("tau")
        b.set_title("component modes of the fit")
        b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "transients.png"), dpi=130)
    plt.close(fig)
    f = s.get("flutter")
    if not f:
        failures.append("no flutter crossing in the sweep")
    else:
        print(f"flutter: Q/Q_exp = {f['q_ratio']:.4f} (paper 0.92), V* = {f['speed_index']:.4f} (experiment {V_EXP}, "
              f"{100 * (f['speed_index'] / V_EXP - 1):+.1f} %), omega_f/omega_alpha = {f['omega_over_omega_alpha']:.4f} "
              f"(experiment {W_EXP}, {100 * (f['omega_over_omega_alpha'] / W_EXP - 1):+.1f} %)")
        fig, ax = plt.subplots(figsize=(6, 4))
        qs = [p["q_ratio"] for p in pts]
        ss = [p["sigma_over_omega_alpha"][0] for p in pts]
        ax.plot(qs, ss, "o-", label="dominant mode (q1 fit)")
        ax.axhline(0, color="k", lw=0.5)
        ax.axvline(f["q_ratio"], color="tab:red", ls="--", label=f"flutter {f['q_ratio']:.3f} Q_exp")
        ax.axvline(0.92, color="0.5", ls=":", label="paper 0.92 Q_exp")
        ax.axvline(1.0, color="0.2", ls="-.", label="experiment")
        ax.set_xlabel("Q / Q_exp")
        ax.set_ylabel("sigma / omega_alpha")
        ax.legend(fontsize=8)
        fig.savefig(os.path.join(out, "damping.png"), dpi=130, bbox_inches="tight")
        plt.close(fig)
    for x in failures:
        print("FAIL:", x)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
