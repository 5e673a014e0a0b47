#!/usr/bin/env python3
"""Time-step convergence of the coupled aeroelastic problem (Isogai Case A, Q = 0.5), docs/monolithic.md.

Runs `aeromol convergence` on the 81x25 mesh over 20 time units (c/a_inf) for the partitioned
schemes (staggered, STM) and the monolithic ones (ARK IMEX 3, ESDIRK 3, SDIRK 2) at
dt = 0.2 ... 0.025 against a fully implicit reference at dt = 0.00625 with stage tolerances 1e-10.
It plots error vs dt and error vs wall time, and checks every method's observed order against its
design order (+-0.3) on the two finest steps.

usage: run.py AEROMOL SOURCE_DIR OUT_DIR      (resumes: finished runs in OUT_DIR are kept)
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = ["staggered", "stm", "monolithic-imex", "monolithic-implicit", "monolithic-sdirk2"]
DTS = "0.2,0.1,0.05,0.025"
SETS = ["mesh.ni=81", "mesh.nj=25", "aeroelastic.duration=20", "time.atol=1e-10", "time.rtol=1e-10",
        "time.max_newton_iterations=20"]


def main():
    aeromol, source, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    cmd = [aeromol, "convergence", os.path.join(source, "models", "isogai_case_a.toml"), "--dt", DTS,
           "--methods", ",".join(METHODS), "--reference-dt", "0.00625", "--out", out, "--reuse"]
    for s in SETS:
        cmd += ["--set", s]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    summary = json.load(open(os.path.join(out, "summary.json")))
    runs = summary["runs"]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    ok = True
    lines = ["| method | design order | observed order (q), successive steps | q error at the finest step |",
             "|---|---|---|---|"]
    for k, m in enumerate(METHODS):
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
        last = orders[-1] if orders else None
        good = last is not None and abs(last - design) <= 0.3
        ok = ok and good
        lines.append(f"| {m} | {design} | {', '.join(f'{o:.2f}' if o is not None else '-' for o in orders)} | {e[-1]:.2e} |"
                     + ("" if good else " **outside +-0.3**"))
    for d0, p in ((0.2, 1), (0.2, 2), (0.2, 3)):
        xs = [0.025, 0.2]
        ax[0].loglog(xs, [3e-2 * (x / d0) ** p for x in xs], ":", color="gray", lw=0.8)
        ax[0].text(0.03, 3e-2 * (0.03 / d0) ** p, f"O(dt^{p})", fontsize=7, color="gray")
    ax[0].set_xlabel("dt  [c/a_inf]")
    ax[0].set_ylabel("max_t,i |q_i - q_i,ref| / max |q_i,ref|")
    ax[0].set_title("Isogai A, Q=0.5, 81x25, t <= 20: error vs step")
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
    print("orders within +-0.3 of design:", "yes" if ok else "NO")
    return 0 if rc == 0 and ok else 1


if __name__ == "__main__":
    sys.exit(main())
