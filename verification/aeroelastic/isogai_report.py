#!/usr/bin/env python3
"""Isogai Case A (NACA 0012, M 0.8): paper Table 1 side by side, Figs. 5-7 and the damping sweep.

usage: isogai_report.py SWEEP_DIR OUT_DIR [--aeromol BUILD/aeromol] [--fit-start TAU]

SWEEP_DIR is the output of `aeromol sweep models/isogai_case_a.toml --qbar 0.2:0.8:0.1`.
Writes OUT_DIR/table1.md, fig5_responses.png, fig6_fits.png, fig7_components.png, damping.png and
prints the table. Fits are recomputed with `aeromol identify` (same code as the sweep), so the
amplitudes for the plots are available; the window starts at tau = --fit-start (default 5).
"""
import argparse, csv, json, math, os, subprocess

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

# Paper, Table 1: (sigma1, omega1, sigma2, omega2) / omega_alpha
PAPER = {
    0.2: {"CFL3D": (-0.011, 0.794, -0.091, 5.363), "Rausch": (-0.011, 0.790, -0.068, 5.353)},
    0.5: {"CFL3D": (0.004, 0.914, -0.185, 5.347), "Rausch": (0.000, 0.913, -0.148, 5.349)},
    0.8: {"CFL3D": (0.026, 1.027, -0.173, 5.270), "Rausch": (0.017, 1.022, -0.223, 5.317)},
}
QF = {"CFL3D": 0.48, "Rausch": 0.50}


def history(d):
    rows = list(csv.DictReader(open(os.path.join(d, "history.csv"))))
    return [float(r["tau"]) for r in rows], [float(r["q2"]) for r in rows], [float(r["q1"]) for r in rows]


def identify(aeromol, d, signal, start, modes=2):
    out = subprocess.run([aeromol, "identify", os.path.join(d, "history.csv"), "--signal", signal, "--from", str(start),
                          "--modes", str(modes)], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def component(m, tau, t0):
    s = tau - t0
    return math.exp(m["sigma_over_omega_alpha"] * s) * (m["a"] * math.cos(m["omega_over_omega_alpha"] * s) +
                                                        m["b"] * math.sin(m["omega_over_omega_alpha"] * s))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep")
    ap.add_argument("out")
    ap.add_argument("--aeromol", default="build/aeromol")
    ap.add_argument("--fit-start", type=float, default=5.0)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sweep = json.load(open(os.path.join(a.sweep, "sweep.json")))
    points = {round(p["qbar"], 4): p for p in sweep["points"]}

    lines = ["| Qbar | method | sigma1/w_a | w1/w_a | sigma2/w_a | w2/w_a |", "|---|---|---|---|---|---|"]
    fits = {}
    for q in (0.2, 0.5, 0.8):
        if q not in points:
            continue
        d = points[q]["directory"]
        f = identify(a.aeromol, d, "q2", a.fit_start)
        fits[q] = (d, f)
        m = f["modes"]
        lines.append(f"| {q} | aeromol (q2 fit, tau >= {a.fit_start:g}) | {m[0]['sigma_over_omega_alpha']:+.4f} | "
                     f"{m[0]['omega_over_omega_alpha']:.4f} | {m[1]['sigma_over_omega_alpha']:+.4f} | "
                     f"{m[1]['omega_over_omega_alpha']:.4f} |")
        for name, v in PAPER[q].items():
            lines.append(f"| | {name} (paper) | {v[0]:+.3f} | {v[1]:.3f} | {v[2]:+.3f} | {v[3]:.3f} |")
    qf = sweep.get("flutter")
    lines.append("")
    lines.append(f"Flutter Qbar (quadratic interpolation of sigma1): aeromol "
                 f"{qf['qbar']:.3f}" if qf else "Flutter Qbar: no crossing")
    lines.append(f"paper: CFL3D {QF['CFL3D']}, Rausch {QF['Rausch']}")
    # Mode-2 sensitivity to the window start
    lines.append("")
    lines.append("Window sensitivity (Qbar 0.5, q2 fit): tau_start, sigma1, w1, sigma2, w2, relative residual")
    if 0.5 in fits:
        for s in (0.0, 2.0, 5.0, 10.0, 15.0):
            f = identify(a.aeromol, fits[0.5][0], "q2", s)
            m = f["modes"]
            lines.append(f"- {s:g}: {m[0]['sigma_over_omega_alpha']:+.4f}, {m[0]['omega_over_omega_alpha']:.4f}, "
                         f"{m[1]['sigma_over_omega_alpha']:+.4f}, {m[1]['omega_over_omega_alpha']:.4f}, "
                         f"{f['relative_residual']:.4f}")
    text = "\n".join(lines)
    open(os.path.join(a.out, "table1.md"), "w").write(text + "\n")
    print(text)

    # Fig. 5: responses of q2; Fig. 6: fits; Fig. 7: component modes
    for figname, kind in (("fig5_responses.png", "data"), ("fig6_fits.png", "fit"), ("fig7_components.png", "comp")):
        fig, axes = plt.subplots(len(fits), 1, figsize=(8, 2.6 * len(fits)), sharex=True)
        for ax, (q, (d, f)) in zip(axes if len(fits) > 1 else [axes], sorted(fits.items())):
            tau, q2, _ = history(d)
            t0 = f["from_tau"]
            if kind in ("data", "fit"):
                ax.plot(tau, q2, "k-", lw=1.2, label="aeromol q2")
            if kind == "fit":
                ft = [x for x in tau if x >= t0]
                ax.plot(ft, [f["a0"] + sum(component(m, x, t0) for m in f["modes"]) for x in ft], "r--", lw=1.0,
                        label=f"two-mode fit (tau >= {t0:.3g})")
            if kind == "comp":
                ft = [x for x in tau if x >= t0]
                for i, m in enumerate(f["modes"]):
                    ax.plot(ft, [component(m, x, t0) for x in ft], lw=1.0,
                            label=f"mode {i+1}: sigma/w_a {m['sigma_over_omega_alpha']:+.4f}, "
                                  f"w/w_a {m['omega_over_omega_alpha']:.3f}")
            ax.set_ylabel("q2")
            ax.set_title(f"Qbar = {q}", fontsize=10)
            ax.legend(fontsize=8, loc="upper left")
            ax.grid(alpha=0.3)
        (axes[-1] if len(fits) > 1 else axes).set_xlabel("tau = omega_alpha t")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, figname), dpi=110)
        plt.close(fig)

    # Damping and frequency vs Qbar
    qs = sorted(points)
    s1 = [points[q]["sigma_over_omega_alpha"][0] if points[q]["sigma_over_omega_alpha"] else float("nan") for q in qs]
    w1 = [points[q]["omega_over_omega_alpha"][0] if points[q]["omega_over_omega_alpha"] else float("nan") for q in qs]
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    ax[0].plot(qs, s1, "ko-", label="aeromol (sweep)")
    for name, mk in (("CFL3D", "s"), ("Rausch", "^")):
        ax[0].plot(list(PAPER), [PAPER[q][name][0] for q in PAPER], mk, mfc="none", label=f"{name} (paper Table 1)")
        ax[1].plot(list(PAPER), [PAPER[q][name][1] for q in PAPER], mk, mfc="none", label=name)
    ax[0].axhline(0, color="gray", lw=0.8)
    if qf:
        ax[0].axvline(qf["qbar"], color="k", ls="--", lw=0.8, label=f"aeromol Qbar_f = {qf['qbar']:.3f}")
    ax[0].set_xlabel("Qbar"); ax[0].set_ylabel("sigma1 / omega_alpha"); ax[0].legend(fontsize=8); ax[0].grid(alpha=0.3)
    ax[1].plot(qs, w1, "ko-", label="aeromol")
    ax[1].set_xlabel("Qbar"); ax[1].set_ylabel("omega1 / omega_alpha"); ax[1].legend(fontsize=8); ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "damping.png"), dpi=110)


if __name__ == "__main__":
    main()
