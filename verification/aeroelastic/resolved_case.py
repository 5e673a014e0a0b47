#!/usr/bin/env python3
"""Verification: paper Table 1 on the resolved case (issue 15 item 6), against the linear analysis

usage: resolved_case.py AEROMOL_BIN SOURCE_DIR OUT_DIR

models/isogai_case_a_resolved.toml is Isogai Case A on the mesh and far field on which the linear
flutter point is converged to about 0.005 in Qbar (200 chords with a sponge layer, 321 x 247 with
225 surface points, curvature-corrected wall, van Albada constant 1e-4, the static-mode mesh
motion). This runs the paper's protocol on it (STM, dt 0.1, 100 c/a_inf, dq/dt(0) = (2, 0.01),
two-mode fit of q2 from tau 5) at Qbar 0.2, 0.4, 0.5 and 0.8 (`aeromol sweep`, about 1.5 h on two
cores), the linear analysis of the same case (`aeromol flutter`: the crossing in about 15 min,
then its spectrum watch, which took more than 24 min on 2026-12-25), and
isogai_report.py for Table 1 and the figures (OUT_DIR/report). Runs whose output exists are reused.
Writes OUT_DIR/resolved_case.{md,csv}. Exit status 1 if a run fails; 2 if the sweep's flutter Qbar
differs from the linear one by more than issue 15 item 5's 0.005."""
import csv, json, os, subprocess, sys

QBARS = "0.2,0.4,0.5,0.8"
CFL3D = {0.2: (-0.011, 0.794), 0.5: (0.004, 0.914), 0.8: (0.026, 1.027)}


def run(cmd, what):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tail = (r.stdout + r.stderr).strip().splitlines()
        sys.exit(f"resolved_case.py: {what} failed (exit {r.returncode}): {tail[-1] if tail else ''}")


def main():
    exe, src, out = sys.argv[1:4]
    case = os.path.join(src, "models", "isogai_case_a_resolved.toml")
    sweep_dir, flutter_dir, report_dir = (os.path.join(out, d) for d in ("sweep", "flutter", "report"))
    if not os.path.exists(os.path.join(sweep_dir, "sweep.json")):
        run([exe, "sweep", case, "--qbar", QBARS, "--out", sweep_dir, "--set", "analysis.threads=1"], "aeromol sweep")
    if not os.path.exists(os.path.join(flutter_dir, "flutter.json")):
        run([exe, "flutter", case, "--out", flutter_dir, "-q"], "aeromol flutter")
    here = os.path.dirname(os.path.abspath(__file__))
    run([sys.executable, os.path.join(here, "isogai_report.py"), sweep_dir, report_dir, "--aeromol", exe],
        "isogai_report.py")
    sweep = json.load(open(os.path.join(sweep_dir, "sweep.json")))
    linear = json.load(open(os.path.join(flutter_dir, "flutter.json")))
    branch = linear["modes"][0]
    locus = {round(q, 4): (s, w) for q, s, w in
             zip(branch["qbar"], branch["sigma_over_omega_alpha"], branch["omega_over_omega_alpha"])}
    rows = []
    for p in sweep["points"]:
        q = round(p["qbar"], 4)
        s, w = p["sigma_over_omega_alpha"][0], p["omega_over_omega_alpha"][0]
        lin = locus.get(q, (None, None))
        rows.append({"qbar": q, "sigma1_stm": s, "omega1_stm": w, "sigma1_linear": lin[0], "omega1_linear": lin[1],
                     "sigma1_cfl3d": CFL3D.get(q, (None,))[0], "omega1_cfl3d": CFL3D.get(q, (None, None))[1]})
    qf_sweep, qf_linear = sweep["flutter"]["qbar"], linear["qbar_flutter"]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "resolved_case.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fmt = lambda v, d: "" if v is None else f"{v:+.{d}f}"
    lines = ["| Qbar | sigma1/w_a STM | linear | CFL3D (paper) | w1/w_a STM | linear | CFL3D |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['qbar']} | {fmt(r['sigma1_stm'], 4)} | {fmt(r['sigma1_linear'], 5)} | "
                     f"{fmt(r['sigma1_cfl3d'], 3)} | {r['omega1_stm']:.4f} | "
                     f"{'' if r['omega1_linear'] is None else format(r['omega1_linear'], '.4f')} | "
                     f"{'' if r['omega1_cfl3d'] is None else r['omega1_cfl3d']} |")
    lines.append("")
    lines.append(f"Flutter Qbar: sweep (quadratic through {sweep['flutter']['points_used']}) {qf_sweep:.4f}, "
                 f"linear {qf_linear:.5f} (omega_f/omega_a {linear['omega_flutter_over_omega_alpha']:.5f}); "
                 f"paper CFL3D 0.48, Rausch 0.50")
    text = "\n".join(lines)
    open(os.path.join(out, "resolved_case.md"), "w").write(text + "\n")
    print(text)
    if abs(qf_sweep - qf_linear) > 0.005:
        print(f"sweep and linear flutter Qbar differ by {abs(qf_sweep - qf_linear):.4f} > 0.005")
        sys.exit(2)


if __name__ == "__main__":
    main()
