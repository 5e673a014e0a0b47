#!/usr/bin/env python3
"""Plots of a coupling or convergence study directory (aeromol coupling / convergence):
sigma_1 error and displacement error vs wall time, one marker per (method, dt).

usage: plot_coupling.py STUDY_DIR [OUT.png]
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    d = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(d, "coupling.png")
    runs = []
    for name in ("summary_convergence.json", "summary.json"):
        p = os.path.join(d, name)
        if os.path.exists(p):
            runs += json.load(open(p))["runs"]
    seen, rs = set(), []
    for r in runs:
        key = (r["method"], r["dt"])
        if r["method"] != "reference" and key not in seen and r.get("error_q") is not None:
            seen.add(key)
            rs.append(r)
    methods = sorted({r["method"] for r in rs})
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for k, m in enumerate(methods):
        mr = sorted([r for r in rs if r["method"] == m], key=lambda r: -r["dt"])
        w = [r["wall_seconds"] for r in mr]
        es = [r["error_sigma"][0] if r["error_sigma"] else None for r in mr]
        eq = [r["error_q"] for r in mr]
        ax[0].loglog(w, es, "o-", color=f"C{k}", label=m)
        ax[1].loglog(w, eq, "o-", color=f"C{k}", label=m)
        for x, y, r in zip(w, es, mr):
            if y:
                ax[0].annotate(f"{r['dt']:g}", (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax[0].set_ylabel("|sigma1 - sigma1,ref| / omega_alpha")
    ax[1].set_ylabel("max_t,i |q_i - q_i,ref| / max |q_i,ref|")
    for a in ax:
        a.set_xlabel("wall time of the run [s]")
        a.grid(True, which="both", alpha=0.3)
    ax[0].set_title("damping error vs cost (labels: dt)")
    ax[1].set_title("displacement error vs cost")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
