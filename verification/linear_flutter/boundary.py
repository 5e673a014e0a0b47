#!/usr/bin/env python3
"""Verification: the transonic dip of Isogai Case A on the NACA 64A010 (issue 15 item 7).

usage: boundary.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ] [--case models/CASE.toml]   (default 159 49)

`aeromol flutter models/isogai_case_a_64a010.toml --mach 0.7:0.9:0.025` (a = -2, x_alpha 1.8,
r_alpha^2 3.48, omega_h/omega_alpha 1, mu 60), with the Arnoldi check off. Mach numbers whose
steady state does not reach the default 10-order drop (the steady limit cycle of issue 12 near
M 0.9) are run again with steady.residual_drop = 5.5 and marked so in the outputs.
`--case` runs another case the same way (e.g. models/isogai_case_a.toml, NACA 0012 with the
paper's r_alpha). Writes OUT_DIR/boundary.{csv,json,png}: the flutter speed index V_f = U/(b omega_alpha sqrt(mu))
and omega_f/omega_alpha against M. Exit 1 if no Mach number has a flutter point."""
import csv, json, os, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from far_field import option  # noqa: E402

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def flutter(exe, case, out, extra):
    path = os.path.join(out, "flutter.json")
    if not os.path.exists(path):
        subprocess.run([exe, "flutter", case, "-q", "--out", out, "--set", "flutter.arnoldi_check=false"] + extra)
    with open(path) as f:
        return json.load(f)


def main():
    case_name = option("--case", "models/isogai_case_a_64a010.toml")
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a != case_name]
    exe, src, out = args[:3]
    ni, nj = (int(args[3]), int(args[4])) if len(args) > 4 else (159, 49)
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, case_name)
    mesh = ["--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}"]
    machs = [round(0.7 + 0.025 * i, 3) for i in range(9)]
    first = flutter(exe, case, os.path.join(out, "all"), mesh + ["--mach", "0.7:0.9:0.025"])
    found = {round(p["mach"], 3): p for p in first.get("points", []) if p.get("qbar_flutter") is not None}
    rows, missing = [], []
    for m in machs:
        d = os.path.join(out, "all", f"mach_{m:.4f}", "flutter.json")
        with open(d) as f:
            s = json.load(f)
        if "failure" in s and s["failure"].startswith("steady state"):
            missing.append(m)
            continue
        p = found.get(m)
        rows.append({"mach": m, "speed_index_flutter": p["speed_index_flutter"] if p else None,
                     "qbar_flutter": p["qbar_flutter"] if p else None,
                     "omega_flutter_over_omega_alpha": p["omega_flutter_over_omega_alpha"] if p else None,
                     "steady_drop_orders": s["steady"]["residual_drop_orders"], "note": "" if p else "no onset"})
    if missing:
        # Single-level ILU(0) for the retry: with the steady multigrid (the default since
        # 2026-12-23) the 64A010 at M 0.875 stalls at 4.92 orders in 600 iterations, where ILU(0)
        # reaches 5.5 and the reference's Qbar_f 0.29480 (measured 2026-12-24).
        retry = flutter(exe, case, os.path.join(out, "retry"),
                        mesh + ["--mach", ",".join(f"{m:g}" for m in missing), "--set", "steady.residual_drop=5.5",
                                "--set", "steady.max_iterations=600", "--set", "steady.multigrid_levels=1"])
        again = {round(p["mach"], 3): p for p in retry.get("points", []) if p.get("qbar_flutter") is not None}
        for m in missing:
            with open(os.path.join(out, "retry", f"mach_{m:.4f}", "flutter.json")) as f:
                s = json.load(f)
            p = again.get(m)
            rows.append({"mach": m, "speed_index_flutter": p["speed_index_flutter"] if p else None,
                         "qbar_flutter": p["qbar_flutter"] if p else None,
                         "omega_flutter_over_omega_alpha": p["omega_flutter_over_omega_alpha"] if p else None,
                         "steady_drop_orders": s.get("steady", {}).get("residual_drop_orders"),
                         "note": "steady state to 5.5 orders" if p else s.get("failure", "no onset")})
    rows.sort(key=lambda r: r["mach"])
    for r in rows:
        v = r["speed_index_flutter"]
        print(f"M {r['mach']:.3f}: " + (f"V_f {v:.4f} w_f/w_a {r['omega_flutter_over_omega_alpha']:.4f}" if v else "-")
              + f" (steady {r['steady_drop_orders']:.2f} orders) {r['note']}")
    with open(os.path.join(out, "boundary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "boundary.json"), "w") as f:
        json.dump({"mesh": [ni, nj], "rows": rows}, f, indent=1)
    pts = [r for r in rows if r["speed_index_flutter"]]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for a, key, label in ((ax[0], "speed_index_flutter", "flutter speed index V_f"),
                          (ax[1], "omega_flutter_over_omega_alpha", "omega_f / omega_alpha")):
        full = [r for r in pts if not r["note"]]
        part = [r for r in pts if r["note"]]
        a.plot([r["mach"] for r in pts], [r[key] for r in pts], "-", color="C0")
        a.plot([r["mach"] for r in full], [r[key] for r in full], "o", color="C0", label="steady state to 10 orders")
        a.plot([r["mach"] for r in part], [r[key] for r in part], "s", mfc="none", color="C0",
               label="steady state to 5.5 orders")
        for r in pts:
            a.annotate(f"{r[key]:.3f}", (r["mach"], r[key]), textcoords="offset points", xytext=(4, 4), fontsize=7)
        a.set_xlabel("Mach number")
        a.set_ylabel(label)
    none = [r["mach"] for r in rows if not r["speed_index_flutter"]]
    if none:
        ax[0].text(0.02, 0.95, f"no onset in the case's Qbar range at M {', '.join(f'{m:g}' for m in none)}",
                   transform=ax[0].transAxes, fontsize=8, va="top")
    ax[0].legend(fontsize=8, loc="lower left")
    fig.suptitle(f"{os.path.basename(case_name)}, {ni}x{nj}: linear flutter boundary (aeromol flutter --mach)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "boundary.png"), dpi=110)
    sys.exit(0 if pts else 1)


if __name__ == "__main__":
    main()
