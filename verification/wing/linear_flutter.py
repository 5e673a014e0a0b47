#!/usr/bin/env python3
"""AGARD 445.6 flutter from the linearized coupled system against time marching (issue 15 item 9).

Usage: linear_flutter.py AEROMOL PROJECT_DIR OUT_DIR [--flutter DIR] [--run] [--boundary DIR] [--paper DIR]

Without --run it reads the `aeromol flutter` result DIR (default: the committed coarse-mesh result,
verification/wing/reference/coarse_linear: models/agard445_6_coarse.toml, 97x17x21, M 0.901,
Q/Q_exp 0.7 ... 1.2, iterative shifted solves with the greedy reduced model; about 25 min on two
threads). With --run it first runs `aeromol flutter models/agard445_6_coarse.toml` into
OUT_DIR/flutter.

It plots the mode-1 and mode-2 root locus (damping and frequency against Q/Q_exp) with the
time-marching points of the same mesh (verification/wing/reference/coarse_sweep_imex: monolithic IMEX,
dt 0.3, time-converged there, docs/wing.md; coarse_sweep: STM, dt 0.3) and both flutter points.

Checks (exit status 1 if one fails), the standard of issue 15 item 5 for the section:
- mode 1 at Q = 0.9, 1.0, 1.1 Q_exp: sigma within 2e-4 omega_alpha and omega within 0.2 % of the
  IMEX transients';
- the flutter Q/Q_exp within 0.005 of the IMEX sweep's quadratic interpolation.
- M 0.678 (a second Mach number): one IMEX transient at the linear flutter point
  (reference/time_marching_m0.678); its mode-1 damping over the root locus' slope puts the
  time-marching flutter point within 0.005 in Q/Q_exp of the linear one, its frequency within 0.2 %.
The experiment (V* 0.3700, omega_f/omega_alpha 0.4225) and the paper (0.92 Q_exp) are printed, not
checked: the coarse mesh is not the paper's.

With --boundary DIR (default: verification/wing/reference/coarse_boundary, if present) it also plots
the flutter speed index and frequency against Mach from DIR/m<MACH>/flutter.json (one `aeromol
flutter` per test condition of Yates' table) with the experiment, and with --paper DIR (default:
verification/wing/reference/paper_mesh, if present) the points computed on the paper's 193x33x41 mesh.
"""
import json
import os
import subprocess
import sys

from common import parse_args

V_EXP, W_EXP, Q_PAPER = 0.3700, 0.4225, 0.92
# Yates, AGARD R-765, weakened model 3 in air (../shared/data/agard445.6/README.md).
EXPERIMENT = {0.499: (0.4459, 128.1 / 239.3), 0.678: (0.4174, 113.0 / 239.3), 0.901: (0.3700, 101.1 / 239.3),
              0.954: (0.3059, 91.1 / 239.3)}


def main():
    aeromol, project, out, opts, on = parse_args(sys.argv[1:], ("--flutter", "--boundary", "--paper"), ("--run",))
    ref = os.path.join(project, "verification", "wing", "reference")
    d = opts.get("--flutter", os.path.join(ref, "coarse_linear"))
    if on["--run"]:
        d = os.path.join(out, "flutter")
        subprocess.run([aeromol, "flutter", os.path.join(project, "models", "agard445_6_coarse.toml"), "--out", d],
                       check=False)
    f = json.load(open(os.path.join(d, "flutter.json")))
    imex = json.load(open(os.path.join(ref, "coarse_sweep_imex", "sweep.json")))
    stm = json.load(open(os.path.join(ref, "coarse_sweep", "sweep.json")))
    failures = []
    m1 = f["modes"][0]
    q = m1["q_ratio"]
    rows = []
    for p in imex["points"]:
        k = min(range(len(q)), key=lambda i: abs(q[i] - p["q_ratio"]))
        if abs(q[k] - p["q_ratio"]) > 1e-9:
            failures.append(f"Q/Q_exp {p['q_ratio']} is not a root-locus point")
            continue
        s_lin, w_lin = m1["sigma_over_omega_alpha"][k], m1["omega_over_omega_alpha"][k]
        s_tm, w_tm = p["sigma_over_omega_alpha"][0], p["omega_over_omega_alpha"][0]
        rows.append((p["q_ratio"], s_lin, s_tm, w_lin, w_tm))
        if abs(s_lin - s_tm) > 2e-4:
            failures.append(f"Q/Q_exp {p['q_ratio']}: sigma1 linear {s_lin:+.5f}, IMEX {s_tm:+.5f}")
        if abs(w_lin / w_tm - 1) > 2e-3:
            failures.append(f"Q/Q_exp {p['q_ratio']}: omega1 linear {w_lin:.5f}, IMEX {w_tm:.5f}")
    qf, qf_tm = f.get("q_ratio_flutter"), imex["flutter"]["q_ratio"]
    if qf is None:
        failures.append("no flutter point in the linear result")
    elif abs(qf - qf_tm) > 0.005:
        failures.append(f"flutter Q/Q_exp linear {qf:.5f}, IMEX {qf_tm:.5f}")
    print(f"{'Q/Q_exp':>8} {'sigma1 lin':>11} {'sigma1 IMEX':>11} {'omega1 lin':>10} {'omega1 IMEX':>11}")
    for r in rows:
        print(f"{r[0]:8.3f} {r[1]:+11.5f} {r[2]:+11.5f} {r[3]:10.5f} {r[4]:11.5f}")
    st = f["statistics"]
    if qf is not None:
        print(f"flutter: linear Q/Q_exp {qf:.5f} (V* {f['speed_index_flutter']:.5f}, omega_f/omega_alpha "
              f"{f['omega_flutter_over_omega_alpha']:.5f}); IMEX sweep {qf_tm:.5f} (V* {imex['flutter']['speed_index']:.5f},"
              f" {imex['flutter']['omega_over_omega_alpha']:.5f}); STM sweep {stm['flutter']['q_ratio']:.5f}")
        print(f"experiment V* {V_EXP}, omega_f/omega_alpha {W_EXP}; paper {Q_PAPER} Q_exp")
    print(f"linear analysis: {st.get('reduced_solves')} shifted solves ({st.get('krylov', {}).get('iterations_per_solve', 0):.0f}"
          f" GMRES iterations each), {f['wall_seconds']:.0f} s")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for b, col in ((0, 0), (1, 1)):
        mb = f["modes"][b]
        ax[0, col].plot(mb["q_ratio"], mb["sigma_over_omega_alpha"], "-", color="C0", label="linearized (aeromol flutter)")
        ax[1, col].plot(mb["q_ratio"], mb["omega_over_omega_alpha"], "-", color="C0", label="linearized")
        for s, name, mk, c in ((imex, "monolithic IMEX transients", "o", "C1"), (stm, "STM transients", "s", "C2")):
            qs = [p["q_ratio"] for p in s["points"]]
            ax[0, col].plot(qs, [p["sigma_over_omega_alpha"][b] for p in s["points"]], mk, color=c, mfc="none",
                            label=name)
            ax[1, col].plot(qs, [p["omega_over_omega_alpha"][b] for p in s["points"]], mk, color=c, mfc="none",
                            label=name)
        ax[0, col].axhline(0, color="k", lw=0.5)
        ax[0, col].set_ylabel(f"mode {b + 1}: sigma / omega_alpha")
        ax[1, col].set_ylabel(f"mode {b + 1}: omega / omega_alpha")
        ax[1, col].set_xlabel("Q / Q_exp")
    if qf is not None:
        ax[0, 0].plot([qf], [0], "*", ms=14, color="C0",
                      label=f"linear flutter {qf:.4f} Q_exp, w_f/w_a {f['omega_flutter_over_omega_alpha']:.4f}")
        ax[0, 0].plot([qf_tm], [0], "x", ms=10, color="C1", label=f"IMEX sweep {qf_tm:.4f} Q_exp")
        ax[0, 0].axvline(Q_PAPER, color="gray", ls=":", label=f"paper {Q_PAPER} Q_exp (193x33x41)")
    ax[0, 0].legend(fontsize=8)
    ax[0, 1].legend(fontsize=8)
    fig.suptitle("AGARD 445.6, M 0.901, coarse C-H mesh 97x17x21: root locus of the linearized coupled system "
                 "against time marching")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wing_linear_flutter.png"), dpi=110)

    def boundary(bdir):
        pts = []
        if os.path.isdir(bdir):
            for name in sorted(os.listdir(bdir)):
                p = os.path.join(bdir, name, "flutter.json")
                if name.startswith("m") and os.path.exists(p):
                    j = json.load(open(p))
                    if j.get("speed_index_flutter") is not None:
                        pts.append((j["mach"], j["speed_index_flutter"], j["omega_flutter_over_omega_alpha"],
                                    j["q_ratio_flutter"]))
        return sorted(pts)

    # The coarse mesh at every test condition and, where run, the paper's 193x33x41 mesh.
    series = [(boundary(opts.get("--boundary", os.path.join(ref, "coarse_boundary"))), "97x17x21", "o-", "C0"),
              (boundary(opts.get("--paper", os.path.join(ref, "paper_mesh"))), "193x33x41 (paper's mesh)", "D-", "C3")]
    if series[0][0]:
        print(f"{'mesh':>10} {'M':>6} {'V* lin':>8} {'V* exp':>8} {'w_f/w_a lin':>12} {'w_f/w_a exp':>12} {'Q/Q_exp':>8}")
        for pts, label, _, _ in series:
            for mach, v, w, qq in pts:
                ve, we = EXPERIMENT.get(round(mach, 3), (float("nan"), float("nan")))
                print(f"{label.split()[0]:>10} {mach:6.3f} {v:8.4f} {ve:8.4f} {w:12.4f} {we:12.4f} {qq:8.4f}")
        if any(pts for pts, _, _, _ in series):
            fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
            ms = sorted(EXPERIMENT)
            ax[0].plot(ms, [EXPERIMENT[m][0] for m in ms], "ks--", mfc="none", label="experiment (Yates)")
            ax[1].plot(ms, [EXPERIMENT[m][1] for m in ms], "ks--", mfc="none", label="experiment (Yates)")
            for pts, label, mk, c in series:
                if pts:
                    ax[0].plot([p[0] for p in pts], [p[1] for p in pts], mk, color=c, label=f"aeromol, linearized, {label}")
                    ax[1].plot([p[0] for p in pts], [p[2] for p in pts], mk, color=c, label=f"aeromol, linearized, {label}")
            # The paper's M 0.9 point: flutter at 0.92 Q_exp, i.e. V* = 0.3700 sqrt(0.92) (V* ~ sqrt(Q)).
            ax[0].plot([0.901], [V_EXP * Q_PAPER ** 0.5], "v", color="C2", ms=8,
                       label=f"the paper (CFL3D STM, 193x33x41): {Q_PAPER} Q_exp")
            ax[0].set_ylabel("flutter speed index V*")
            ax[1].set_ylabel("omega_f / omega_alpha")
            for a in ax:
                a.set_xlabel("Mach")
                a.legend(fontsize=8)
            fig.suptitle("AGARD 445.6 flutter boundary (Euler, linearized coupled system)")
            fig.tight_layout()
            fig.savefig(os.path.join(out, "wing_flutter_boundary.png"), dpi=110)
    # A second Mach number: one monolithic IMEX transient at M 0.678 at the linear flutter point
    # (verification/wing/reference/time_marching_m0.678, Q/Q_exp 1.05264, dt 0.3, 120 c_r/a_inf).
    # Its mode-1 damping, divided by the root locus' slope there, is the time-marching estimate of
    # how far the flutter point lies from the linear one: within 0.005 in Q/Q_exp, as at M 0.901,
    # and the frequency within 0.2 %.
    tm_dir = os.path.join(ref, "time_marching_m0.678")
    lin_dir = os.path.join(opts.get("--boundary", os.path.join(ref, "coarse_boundary")), "m0.678")
    if os.path.exists(os.path.join(tm_dir, "summary.json")) and os.path.exists(os.path.join(lin_dir, "flutter.json")):
        tm = json.load(open(os.path.join(tm_dir, "summary.json")))
        lin = json.load(open(os.path.join(lin_dir, "flutter.json")))
        fit = tm["identification"]["q1"]["modes"][0]
        s_tm, w_tm = fit["sigma_over_omega_alpha"], fit["omega_over_omega_alpha"]
        qf_lin, w_lin = lin["q_ratio_flutter"], lin["omega_flutter_over_omega_alpha"]
        mode = lin["modes"][lin["flutter_mode"] - 1]
        qs, ss = mode["q_ratio"], mode["sigma_over_omega_alpha"]
        k = max(i for i in range(len(qs) - 1) if qs[i] <= qf_lin)
        slope = (ss[k + 1] - ss[k]) / (qs[k + 1] - qs[k])
        shift = -s_tm / slope
        print(f"M 0.678: IMEX transient at the linear flutter point Q/Q_exp {tm['q_ratio']:.5f}: mode 1 sigma/w_a "
              f"{s_tm:+.5f}, w/w_a {w_tm:.5f} (linear: 0, {w_lin:.5f}); flutter Q/Q_exp by time marching "
              f"~ {qf_lin + shift:.5f} (d sigma/dQ {slope:.3f})")
        if abs(tm["q_ratio"] - qf_lin) > 1e-4:
            failures.append(f"M 0.678: the transient is at Q/Q_exp {tm['q_ratio']}, not at the linear {qf_lin:.5f}")
        if abs(shift) > 0.005:
            failures.append(f"M 0.678: the transient's damping {s_tm:+.5f} puts flutter {shift:+.4f} in Q/Q_exp away")
        if abs(w_tm / w_lin - 1) > 2e-3:
            failures.append(f"M 0.678: omega_f linear {w_lin:.5f}, IMEX {w_tm:.5f}")
    for x in failures:
        print("FAILED:", x)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
