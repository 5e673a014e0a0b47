#!/usr/bin/env python3
"""Isogai Case A at Qbar 0.5 on the default 159x49 mesh: the paper's STM scheme at decreasing steps
against the monolithic integrators (issue 5, item 7; docs/verification.md).

Runs (or reuses, when OUT_DIR/<run>/summary.json exists) `aeromol run models/isogai_case_a.toml`
with coupling.scheme = stm at dt 0.1, 0.05, 0.025, 0.0125, monolithic-imex at dt 0.1 and 0.05 and
monolithic-implicit with adaptive CVODE BDF at rtol 1e-8 (atol 1e-10), all from the paper's start (dq/dt(0) = [2.0, 0.01] 1/s), 100 c/a_inf. The damping and frequency of
the near-neutral mode 1 come from the fit of q2 from tau = 5 (its lower-frequency sinusoid).
Writes OUT_DIR/stm_vs_monolithic.csv and .png/.svg: sigma_1 and omega_1 against dt, with the
monolithic values as lines, and the STM differences from the finest monolithic run.
Each run takes 5-20 min on one core; RUNS sets how many run at once (default 2).

usage: stm_vs_monolithic.py AEROMOL SOURCE_DIR OUT_DIR [plot]
"""
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STM_DTS = [0.1, 0.05, 0.025, 0.0125]
MONO_DTS = [0.1, 0.05]
BDF = ("monolithic-bdf", "tight", ["coupling.scheme=monolithic-implicit", "time.integrator=cvode-bdf", "time.rtol=1e-8",
                                  "time.atol=1e-10", "time.max_newton_iterations=20"])


def run_name(scheme, dt):
    return f"{scheme}_dt{dt:g}" if dt != "tight" else f"{scheme}_tight"


def run(aeromol, source, out, scheme, dt, sets=None):
    d = os.path.join(out, run_name(scheme, dt))
    if os.path.exists(os.path.join(d, "summary.json")):
        return d
    case = os.path.join(source, "models", "isogai_case_a.toml")
    cmd = [aeromol, "run", case, "--out", d, "-q"]
    for kv in sets or [f"coupling.scheme={scheme}", f"aeroelastic.dt={dt:g}"]:
        cmd += ["--set", kv]
    subprocess.run(cmd, check=True)
    return d


def modes(summary_path):
    """(sigma, omega)/omega_alpha of both sinusoids of q2's fit, lower frequency first, and the wall time."""
    with open(summary_path) as f:
        s = json.load(f)
    m = sorted(s["identification"]["q2"]["modes"], key=lambda m: m["omega_over_omega_alpha"])
    return [(x["sigma_over_omega_alpha"], x["omega_over_omega_alpha"]) for x in m], s["wall_seconds"]


def main():
    aeromol, source, out = sys.argv[1:4]
    plot_only = len(sys.argv) > 4 and sys.argv[4] == "plot"
    os.makedirs(out, exist_ok=True)
    jobs = [("stm", dt) for dt in STM_DTS] + [("monolithic-imex", dt) for dt in MONO_DTS] + [BDF]
    if not plot_only:
        with ThreadPoolExecutor(max_workers=int(os.environ.get("RUNS", "2"))) as pool:
            list(pool.map(lambda j: run(aeromol, source, out, *j), jobs))
    rows = []
    for scheme, dt, *_ in jobs:
        p = os.path.join(out, run_name(scheme, dt), "summary.json")
        if os.path.exists(p):
            (m1, m2), wall = modes(p)
            rows.append({"scheme": scheme, "dt": dt, "sigma1": m1[0], "omega1": m1[1], "sigma2": m2[0], "omega2": m2[1],
                         "wall_seconds": wall})
    # Reference: the finest fixed-step monolithic run; the tight adaptive BDF run checks it.
    mono = sorted((r for r in rows if r["scheme"] == "monolithic-imex"), key=lambda r: r["dt"])
    if not mono:
        sys.exit("no monolithic-imex run found in " + out)
    ref = mono[0]
    bdf = [r for r in rows if r["scheme"] == "monolithic-bdf"]
    for r in rows:
        for k in ("sigma1", "omega1", "sigma2", "omega2"):
            r[k + "_vs_finest_monolithic_percent"] = 100.0 * (r[k] - ref[k]) / abs(ref[k])
    with open(os.path.join(out, "stm_vs_monolithic.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(f"{r['scheme']:<16} dt {r['dt']:<7} sigma1 {r['sigma1']:+.6f} ({r['sigma1_vs_finest_monolithic_percent']:+.2f} %)"
              f"  omega1 {r['omega1']:.5f} ({r['omega1_vs_finest_monolithic_percent']:+.3f} %)"
              f"  sigma2 {r['sigma2']:+.5f} ({r['sigma2_vs_finest_monolithic_percent']:+.2f} %)"
              f"  omega2 {r['omega2']:.4f} ({r['omega2_vs_finest_monolithic_percent']:+.3f} %)  {r['wall_seconds']:.0f} s")

    stm = sorted((r for r in rows if r["scheme"] == "stm"), key=lambda r: r["dt"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].semilogx([r["dt"] for r in stm], [r["sigma1"] for r in stm], "o-", label="STM (paper's scheme)")
    for r, style in zip(mono, ["-", "--"]):
        ax[0].axhline(r["sigma1"], color="k", ls=style, lw=1, label=f"monolithic ARK3 IMEX, dt {r['dt']:g}")
    for r in bdf:
        ax[0].axhline(r["sigma1"], color="tab:red", ls=":", lw=1.5, label="monolithic CVODE BDF, rtol 1e-8")
    ax[0].axhspan(ref["sigma1"] * 0.99, ref["sigma1"] * 1.01, color="0.85", label="±1 % of the finest monolithic")
    ax[0].set_xlabel("dt (c/a_inf)")
    ax[0].set_ylabel("sigma_1 / omega_alpha")
    ax[0].set_title("Isogai A, Qbar 0.5, 159x49: mode-1 damping")
    ax[0].legend(fontsize=8)
    for key, style, label in (("sigma1", "o-", "sigma_1"), ("sigma2", "s-", "sigma_2"), ("omega1", "^--", "omega_1"),
                              ("omega2", "v--", "omega_2")):
        ax[1].loglog([r["dt"] for r in stm], [abs(r[key + "_vs_finest_monolithic_percent"]) for r in stm], style,
                     label=label)
    ax[1].axhline(1.0, color="0.5", ls=":", label="1 %")
    ax[1].set_xlabel("dt (c/a_inf)")
    ax[1].set_ylabel("|STM - monolithic (IMEX, dt 0.05)|, %")
    ax[1].set_title("STM against the monolithic reference, both modes")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"stm_vs_monolithic.{ext}"), dpi=110)


if __name__ == "__main__":
    main()
