#!/usr/bin/env python3
"""AGARD 445.6, paper's mesh, M 0.901: time marching at the linear analysis' flutter point.

Usage: at_flutter_point.py AEROMOL PROJECT_DIR OUT_DIR [--run DIR]

The linear analysis (verification/wing/reference/paper_mesh/m0.901/flutter.json) puts flutter at
Q_f/Q_exp = 0.95374, where mode 1 should neither grow nor decay. The committed monolithic IMEX
transient there (reference/paper_mesh/m0.901_imex_at_linear_flutter: 400 steps of dt 0.3, the
model's per-unknown atol; its command is in docs/wing.md, about 8 h on two threads) is identified
by `aeromol identify` from tau = 5, 10 and 15 (eq. 9, two modes). --run DIR reads another run's
history instead.

Checks (the issue's standard for time marching against the linear point): the dominant damping
of q1 and q2 within 2e-4 omega_alpha of zero for every window, and their frequency within 0.2 %
of the linear omega_f. Writes OUT_DIR/at_flutter_point.{json,png}; exit status 1 if a check fails.
"""
import json
import os
import sys

import numpy as np

from common import identify, parse_args

SIGMA_TOL, OMEGA_TOL = 2e-4, 2e-3


def main():
    aeromol, project, out, opts, _ = parse_args(sys.argv[1:], value_flags=("--run",))
    ref = os.path.join(project, "verification", "wing", "reference", "paper_mesh")
    run = opts.get("--run", os.path.join(ref, "m0.901_imex_at_linear_flutter"))
    history = os.path.join(run, "history.csv")
    with open(os.path.join(ref, "m0.901", "flutter.json")) as f:
        linear = json.load(f)
    omega_f = linear["omega_flutter_over_omega_alpha"]
    os.makedirs(out, exist_ok=True)

    fits, failures = [], []
    for signal in ("q1", "q2"):
        for start in (5, 10, 15):
            fit = identify(aeromol, history, signal, start)
            dominant = min(fit["modes"], key=lambda m: abs(m["sigma_over_omega_alpha"]))
            row = {"signal": signal, "from_tau": start, "sigma_over_omega_alpha": dominant["sigma_over_omega_alpha"],
                   "omega_over_omega_alpha": dominant["omega_over_omega_alpha"],
                   "relative_residual": fit["relative_residual"], "fit": fit}
            fits.append(row)
            print(f"{signal} from tau {start:>2}: sigma/w_a {row['sigma_over_omega_alpha']:+.2e}, "
                  f"w/w_a {row['omega_over_omega_alpha']:.5f} (linear {omega_f:.5f}), "
                  f"fit residual {fit['relative_residual']:.1e}")
            if abs(row["sigma_over_omega_alpha"]) > SIGMA_TOL:
                failures.append(f"{signal} from tau {start}: |sigma| > {SIGMA_TOL}")
            if abs(row["omega_over_omega_alpha"] / omega_f - 1) > OMEGA_TOL:
                failures.append(f"{signal} from tau {start}: omega off by more than {OMEGA_TOL:.1%}")

    with open(os.path.join(out, "at_flutter_point.json"), "w") as f:
        json.dump({"q_ratio": linear["q_ratio_flutter"], "linear_omega_over_omega_alpha": omega_f, "fits": fits,
                   "failures": failures}, f, indent=2)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data = np.genfromtxt(history, delimiter=",", names=True)
    tau, q1 = data["tau"], data["q1"]
    first = next(r for r in fits if r["signal"] == "q1" and r["from_tau"] == 5)["fit"]
    t0 = first["from_tau"]
    model = np.full_like(tau, first["a0"])
    for m in first["modes"]:
        s, w = m["sigma_over_omega_alpha"], m["omega_over_omega_alpha"]
        model += np.exp(s * (tau - t0)) * (m["a"] * np.cos(w * (tau - t0)) + m["b"] * np.sin(w * (tau - t0)))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(tau, q1, "k-", lw=1, label="q1, monolithic IMEX, dt 0.3")
    mask = tau >= t0
    ax[0].plot(tau[mask], model[mask], "r--", lw=1, label="two-mode fit from tau 5")
    ax[0].set_xlabel("tau = omega_alpha t")
    ax[0].set_ylabel("q1")
    ax[0].set_title(f"AGARD 445.6, 193x33x41, M 0.901, Q = {linear['q_ratio_flutter']:.5f} Q_exp")
    ax[0].legend(fontsize=8)
    for signal, marker in (("q1", "o"), ("q2", "s")):
        rows = [r for r in fits if r["signal"] == signal]
        ax[1].plot([r["from_tau"] for r in rows], [r["sigma_over_omega_alpha"] for r in rows], marker + "-",
                   label=signal)
    ax[1].axhline(0.0, color="k", lw=0.8)
    ax[1].axhspan(-SIGMA_TOL, SIGMA_TOL, color="0.9", label="+-2e-4 (standard)")
    ax[1].set_xlabel("fit start tau")
    ax[1].set_ylabel("dominant sigma / omega_alpha")
    ax[1].set_title("linear analysis: sigma = 0 here")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "at_flutter_point.png"), dpi=120)

    for msg in failures:
        print("FAIL:", msg)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
