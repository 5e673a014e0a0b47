#!/usr/bin/env python3
"""Time-step convergence of the coupled aeroelastic problem (Isogai Case A, Q = 0.5), docs/monolithic.md.

Runs `aeromol convergence` on the 81x25 mesh (M 0.8) for the partitioned schemes (staggered,
STM with the paper's linear mesh path, STM with the cubic Hermite path) and the monolithic ones
(ARK IMEX 3, ESDIRK 3, SDIRK 2) at dt = 0.2 ... 0.025 against a fully implicit reference at
dt = 0.00625 with stage tolerances 1e-10. The transient starts smoothly: q'(0) = 0 and a smooth
external force pulse on both modes (aeroelastic.excitation_amplitude). The paper's impulsive
q'(0) starts a stiff aerodynamic initial layer that limits every fixed-step method with an
explicit first stage to first order (docs/monolithic.md); a convergence study of that start is
the `impulsive` mode of this script.
It plots error vs dt and error vs wall time, and checks every method's observed order against its
design order (+-0.3) on the two finest steps.

usage: run.py AEROMOL SOURCE_DIR OUT_DIR [smooth|impulsive|plot]   (resumes: finished runs in OUT_DIR
are kept; plot: only plot and tabulate an existing study directory)
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["staggered", "stm", "stm-hermite", "monolithic-imex", "monolithic-implicit", "monolithic-sdirk2",
           "monolithic-trbdf2"]
DTS = "0.2,0.1,0.05,0.025"
COMMON = ["mesh.ni=81", "mesh.nj=25", "time.atol=1e-10", "time.rtol=1e-10", "time.max_newton_iterations=20",
          "aeroelastic.fit_start=0"]
SMOOTH = COMMON + ["aeroelastic.duration=8", "aeroelastic.initial_velocity=[0,0]",
                   "aeroelastic.excitation_amplitude=[0.002,0.0002]"]
IMPULSIVE = COMMON + ["aeroelastic.duration=20"]
# Observed orders that differ from the design order for a documented reason; these methods are
# held to the observed order instead, so that the check still fails if they change. The paper's
# STM with its linear mesh path within a step: about 1.5 (docs/monolithic.md, finding 3).
KNOWN_ORDER = {"smooth": {"stm": 1.5}}


def main():
    aeromol, source, out = sys.argv[1:4]
    mode = sys.argv[4] if len(sys.argv) > 4 else "smooth"
    sets = SMOOTH if mode == "smooth" else IMPULSIVE
    os.makedirs(out, exist_ok=True)
    cmd = [aeromol, "convergence", os.path.join(source, "models", "isogai_case_a.toml"), "--dt", DTS,
           "--methods", ",".join(METHODS), "--reference-dt", "0.00625", "--out", out, "--reuse"]
    for s in sets:
        cmd += ["--set", s]
    rc = 0
    if mode != "plot":
        print(" ".join(cmd), flush=True)
        rc = subprocess.call(cmd)
    summary = json.load(open(os.path.join(out, "summary.json")))
    runs = summary["runs"]
    start = mode
    if mode == "plot":  # which start the study in OUT_DIR had: the smooth one has the force pulse
        with open(os.path.join(out, "reference", "summary.json")) as f:
            amplitude = json.load(f)["case"]["aeroelastic"]["excitation_amplitude"]
        start = "smooth" if any(a != 0 for a in amplitude) else "impulsive"

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    ok = True
    lines = ["| method | design order | observed order (q), successive steps | q error at the finest step |",
             "|---|---|---|---|"]
    methods = [m for m in METHODS if m in summary["methods"]]
    for k, m in enumerate(methods):
        rs = sorted([r for r in runs if r["method"] == m and r.get("error_q")], key=lambda r: -r["dt"])
        if not rs:
            ok = False
            continue
        dt = [r["dt"] for r in rs]
        e = [r["error_q"] for r in rs]
        w = [r["wall_seconds"] for r in rs]
        ax[0].loglog(dt, e, "o-", label=m, color=f"C{k}")
        ax[1].loglog(w, e, "o-", label=m, color=f"C{k}")
        orders = summary["methods"][m]["observed_order_q"]
        design = summary["methods"][m]["design_order"]
        expected = KNOWN_ORDER.get(start, {}).get(m, design)
        last = orders[-1] if orders else None
        good = last is not None and abs(last - expected) <= 0.3
        ok = ok and good
        note = "" if expected == design else f" (held to the documented {expected})"
        lines.append(f"| {m} | {design} | {', '.join(f'{o:.2f}' if o is not None else '-' for o in orders)} | {e[-1]:.2e} |"
                     + note + ("" if good else " **outside +-0.3**"))
    for d0, p in ((0.2, 1), (0.2, 2), (0.2, 3)):
        xs = [0.025, 0.2]
        ax[0].loglog(xs, [1e-2 * (x / d0) ** p for x in xs], ":", color="gray", lw=0.8)
        ax[0].text(0.026, 1e-2 * (0.026 / d0) ** p, f"O(dt^{p})", fontsize=7, color="gray")
    ax[0].set_xlabel("dt  [c/a_inf]")
    ax[0].set_ylabel("max_t,i |q_i - q_i,ref| / max |q_i,ref|")
    label = summary.get("label", mode)
    ax[0].set_title(f"Isogai A, Q=0.5, M 0.8, 81x25, {label} start: error vs step", fontsize=9)
    ax[1].set_xlabel("wall time of the run [s]")
    ax[1].set_title("error vs cost")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=120)
    table = "\n".join(lines)
    open(os.path.join(out, "orders.md"), "w").write(table + "\n")
    print(table)
    print("orders within +-0.3 of design (or of the documented order):", "yes" if ok else "NO")
    return 0 if rc == 0 and ok else 1


if __name__ == "__main__":
    sys.exit(main())
