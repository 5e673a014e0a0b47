#!/usr/bin/env python3
"""Verification: flutter sensitivities (aeromol flutter, `sensitivities` in flutter.json) against
finite differences of whole analyses, Isogai Case A on NACA 0012, M 0.8.

usage: run.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ]   (default 81 25)

The derivatives dQbar_f/dp and d(omega_f/omega_alpha)/dp for p = x_alpha, r_alpha, a,
omega_h/omega_alpha and mu come from the flutter eigenvalue's left and right eigenvectors, with the
changed section's modes written as combinations of the assembled ones (no flow solve). The check
here is independent of that claim: every perturbed case is a new `aeromol flutter` run (steady
state, coupled Jacobian assembled with the perturbed section's own modes, root locus, crossing),
at p ± h and p ± 2h, combined to a fourth-order central difference.
Check: |analytic - whole-analysis difference| <= 1e-4 max(|analytic|, 1e-3) for both derivatives of
every parameter (the whole analyses' own accuracy limits the bound: see the steps below). Writes OUT_DIR/flutter_sensitivity.{json,csv,png}."""
import csv, json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

# key in flutter.json -> (case key, scale of the value); omega_h/omega_alpha is set through omega_h.
PARAMETERS = {
    "x_alpha": "structure.x_alpha",
    "r_alpha": "structure.r_alpha",
    "a": "structure.a",
    "omega_h_over_omega_alpha": "structure.omega_h",
    "mu": "structure.mu",
}
BOUND = 1e-4


def flutter(exe, case, out, extra):
    if not os.path.exists(os.path.join(out, "flutter.json")):
        subprocess.run([exe, "flutter", case, "-q", "--out", out] + extra, check=True)
    with open(os.path.join(out, "flutter.json")) as f:
        return json.load(f)


def main():
    exe, src, out = sys.argv[1:4]
    ni, nj = (int(sys.argv[4]), int(sys.argv[5])) if len(sys.argv) > 5 else (81, 25)
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "isogai_case_a.toml")
    base = ["--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}", "--set", "flutter.arnoldi_check=false",
            "--set", "analysis.threads=1"]
    nominal = flutter(exe, case, os.path.join(out, "nominal"), base)
    sens = nominal["sensitivities"]
    omega_alpha = nominal["case"]["structure"]["omega_alpha"]
    section = nominal["case"]["structure"]
    # Steps: the whole analyses' flutter points carry errors of about 4e-8 in Qbar_f (the coupled
    # Jacobian's modal columns are central differences, accurate to about 1e-8, with steps scaled by
    # each mode's largest displacement), so h is as large as the truncation error allows: 5 % of the
    # distance to the singular mass matrix (r_alpha = |x_alpha|, 0.065 here) for x_alpha and r_alpha,
    # 0.5 % of the value (at least 1) for the others (for a, steps of 0.07 % and 2 % gave
    # differences of -5e-5 and +6e-5 relative: noise, then truncation).
    singular = section["r_alpha"] - abs(section["x_alpha"])
    jobs = {}
    for name, key in PARAMETERS.items():
        v = sens[name]["value"]
        h = 5e-2 * singular if name in ("x_alpha", "r_alpha") else 5e-3 * max(1.0, abs(v))
        for k in (-2, -1, 1, 2):
            pv = v + k * h
            setting = pv * omega_alpha if name == "omega_h_over_omega_alpha" else pv
            jobs[(name, k)] = (h, base + ["--set", f"{key}={setting!r}", "--set", "flutter.sensitivities=false",
                                  "--set", "flutter.classical=false"],
                               os.path.join(out, f"{name}_{k:+d}"))
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(zip(jobs, pool.map(lambda j: flutter(exe, case, j[2], j[1]), jobs.values())))
    rows, ok = [], True
    for name in PARAMETERS:
        h = jobs[(name, 1)][0]
        q = {k: results[(name, k)]["qbar_flutter"] for k in (-2, -1, 1, 2)}
        w = {k: results[(name, k)]["omega_flutter_over_omega_alpha"] for k in (-2, -1, 1, 2)}
        d4 = lambda f: (f[-2] - 8 * f[-1] + 8 * f[1] - f[2]) / (12 * h)
        row = {"parameter": name, "value": sens[name]["value"], "step": h,
               "dqbar_analytic": sens[name]["dqbar_flutter"], "dqbar_whole_analyses": d4(q),
               "domega_analytic": sens[name]["domega_flutter_over_omega_alpha"], "domega_whole_analyses": d4(w),
               "dqbar_builtin_check": sens[name]["check_dqbar_flutter"]}
        for d in ("dqbar", "domega"):
            a, f = row[f"{d}_analytic"], row[f"{d}_whole_analyses"]
            row[f"{d}_difference"] = abs(a - f)
            row[f"{d}_pass"] = abs(a - f) <= BOUND * max(abs(a), 1e-3)
            ok &= row[f"{d}_pass"]
        rows.append(row)
        print(f"{name:26s} dQbar_f/dp {row['dqbar_analytic']:+.7f} whole analyses {row['dqbar_whole_analyses']:+.7f}"
              f" | d(w_f/w_a)/dp {row['domega_analytic']:+.7f} whole analyses {row['domega_whole_analyses']:+.7f}")
    with open(os.path.join(out, "flutter_sensitivity.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    summary = {"mesh": [ni, nj], "qbar_flutter": nominal["qbar_flutter"],
               "omega_flutter_over_omega_alpha": nominal["omega_flutter_over_omega_alpha"],
               "bound_relative": BOUND, "rows": rows, "pass": ok,
               "nominal_wall_seconds": nominal["wall_seconds"]}
    with open(os.path.join(out, "flutter_sensitivity.json"), "w") as f:
        json.dump(summary, f, indent=1)
    # Elasticities (p / Qbar_f) dQbar_f/dp so that the parameters share one axis.
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    names = [r["parameter"] for r in rows]
    x = range(len(rows))
    for j, (d, ref, label) in enumerate((("dqbar", nominal["qbar_flutter"], "(p / Qbar_f) dQbar_f/dp"),
                                         ("domega", nominal["omega_flutter_over_omega_alpha"],
                                          "(p / w_f) d(w_f/w_a)/dp"))):
        an = [r["value"] / ref * r[f"{d}_analytic"] for r in rows]
        fd = [r["value"] / ref * r[f"{d}_whole_analyses"] for r in rows]
        ax[j].bar([i - 0.2 for i in x], an, 0.4, label="eigenvectors (one analysis)")
        ax[j].bar([i + 0.2 for i in x], fd, 0.4, label="differences of whole analyses (20 runs)")
        ax[j].set_xticks(list(x))
        ax[j].set_xticklabels(names, rotation=20, fontsize=8)
        ax[j].set_ylabel(label)
        ax[j].axhline(0, color="k", lw=0.5)
        ax[j].legend(fontsize=8)
    fig.suptitle(f"Flutter sensitivities, Isogai Case A NACA 0012 M 0.8, {ni}x{nj}: "
                 f"Qbar_f {nominal['qbar_flutter']:.5f}, w_f/w_a {nominal['omega_flutter_over_omega_alpha']:.5f}")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "flutter_sensitivity.png"), dpi=110)
    print("PASS" if ok else "FAIL", f"(bound {BOUND} relative)")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
