#!/usr/bin/env python3
"""Verification: the linear flutter analysis against time marching on a large domain (issue 15 item 6).

usage: far_field_time_marching.py AEROMOL_BIN SOURCE_DIR OUT_DIR [--run] [--domain plain100|capped30|sponge30|sponge200]

Isogai Case A on NACA 0012, M 0.8, Qbar 0.5, on one of three large domains:
- plain100 (the default): the outer boundary at 100 chords, 159x64 (the 159x49 mesh's wall spacing
  and growth ratio, j-lines added out to 100 chords, as far_field.py builds it);
- capped30: the outer boundary at 30 chords with the outward steps capped at 1 chord
  (mesh.normal_max_spacing = 1; 159x67, far_field.py --normal-max-spacing 1). Its flow has weakly
  damped eigenvalues with large modal fractions near the structural one (docs/linear-flutter.md,
  session 28): the linear analysis needs the moments basis' refinement there;
- sponge30: capped30 with a sponge layer in its outer 15 chords;
- sponge200: the outer boundary at 200 chords, steps capped at 1 chord, a sponge layer in the outer
  100 chords (159x237, 37 288 cells), where the large-domain study's Qbar_f has settled to
  0.428 +- 0.004; the linear analysis by the iterative path over Qbar 0.35-0.55.
The linear analysis' mode-1 eigenvalue at Qbar 0.5 is compared with a monolithic fully implicit
transient from a small start (qdot(0) = [0.02, 0.0001], dt 0.1, 300 c/a_inf, the window that
agreed within 4e-5 at 20 chords, docs/linear-flutter.md; on capped30 a 100 c/a_inf window gives
sigma 3e-3 too high, biased by the coupled modes decaying at nearly the same frequency),
identified from tau = 5 and 10 by `aeromol identify` (two modes, eq. 9).

Without --run it reads the committed reference (reference/far_field_time_marching_D100.{csv,json}
, reference/far_field_capped_time_marching_D30.{csv,json},
reference/far_field_sponge_time_marching_D30.{csv,json} or
reference/far_field_sponge_time_marching_D200.{csv,json}: q1, q2 of the transient and the linear
analysis' values); with --run it reruns both first (plain100: about 15 min for the transient and
8 min for the analysis on one core; capped30: 11 and 10 min) and compares those.
Checks: sigma_1 within 2e-4 omega_alpha and omega_1 within 0.2 % of the linear value, for the fits
of q1 and q2 from both starts whose relative residual is at most 1 % (a larger one means the
signal is not two damped sinusoids: on capped30 q2, 1/200 of q1's amplitude, fits with 1.3-1.6 %
from the coupled modes; such fits are reported, not checked). At least two fits must be checked. Writes OUT_DIR/far_field_time_marching.{json,png}; exit 1 on failure.
"""
import csv
import json
import os
import subprocess
import sys

SIGMA_TOL, OMEGA_TOL, FIT_RESIDUAL = 2e-4, 2e-3, 1e-2
STEADY = ["--set", "steady.residual_drop=8", "--set", "steady.max_iterations=2000"]
DOMAINS = {
    "plain100": {"mesh": ["--set", "mesh.ni=159", "--set", "mesh.nj=64", "--set", "mesh.far_field_chords=100.0"],
                 "stem": "far_field_time_marching_D100", "label": "100 chords",
                 "title": "159x64 to 100 chords"},
    "capped30": {"mesh": ["--set", "mesh.ni=159", "--set", "mesh.nj=67", "--set", "mesh.far_field_chords=30.0",
                          "--set", "mesh.normal_max_spacing=1.0"],
                 "stem": "far_field_capped_time_marching_D30", "label": "30 chords, outward steps <= 1",
                 "title": "159x67 to 30 chords, outward steps <= 1 chord"},
    "sponge30": {"mesh": ["--set", "mesh.ni=159", "--set", "mesh.nj=67", "--set", "mesh.far_field_chords=30.0",
                          "--set", "mesh.normal_max_spacing=1.0", "--set", "scheme.sponge_length=15.0",
                          "--set", "scheme.sponge_strength=0.5"],
                 "stem": "far_field_sponge_time_marching_D30", "label": "30 chords, outward steps <= 1, sponge 15",
                 "title": "159x67 to 30 chords, steps <= 1, sponge outer 15"},
    # The large-domain study's 200-chord point (far_field.py --distances 200 --normal-max-spacing 1
    # --sponge-fraction 0.5 --linear-solver iterative --qbar-range 0.35,0.55), where Qbar_f has
    # settled to 0.428 +- 0.004 (docs/linear-flutter.md).
    "sponge200": {"mesh": ["--set", "mesh.ni=159", "--set", "mesh.nj=237", "--set", "mesh.far_field_chords=200.0",
                           "--set", "mesh.normal_max_spacing=1.0", "--set", "scheme.sponge_length=100.0",
                           "--set", "scheme.sponge_strength=0.5"],
                  "linear": ["--set", "flutter.linear_solver=iterative", "--set", "flutter.qbar_first=0.35",
                             "--set", "flutter.qbar_last=0.55"],
                  "stem": "far_field_sponge_time_marching_D200", "label": "200 chords, outward steps <= 1, sponge 100",
                  "title": "159x237 to 200 chords, steps <= 1, sponge outer 100"},
}


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def identify(exe, history, signal, start):
    out = subprocess.run([exe, "identify", history, "--signal", signal, "--modes", "2", "--from", str(start)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def rerun(exe, src, out, domain):
    MESH = DOMAINS[domain]["mesh"] + STEADY
    case = os.path.join(src, "models", "isogai_case_a.toml")
    lin_dir, tm_dir = os.path.join(out, "linear"), os.path.join(out, "transient")
    subprocess.run([exe, "flutter", case, "-q", "--out", lin_dir, "--set", "flutter.arnoldi_check=false",
                    "--set", "flutter.sensitivities=false", "--set", "flutter.classical=false"] + MESH
                   + DOMAINS[domain].get("linear", []), check=True)
    subprocess.run([exe, "run", case, "-q", "--out", tm_dir, "--set", "coupling.scheme=monolithic-implicit",
                    "--set", "aeroelastic.initial_velocity=[0.02, 0.0001]", "--set", "aeroelastic.duration=300",
                    "--set", "output.vtk=false"] + MESH, check=True)
    with open(os.path.join(lin_dir, "flutter.json")) as f:
        s = json.load(f)
    m = s["modes"][0]
    k = min(range(len(m["qbar"])), key=lambda i: abs(m["qbar"][i] - 0.5))
    linear = {"sigma1_at_qbar_0.5": m["sigma_over_omega_alpha"][k], "omega1_at_qbar_0.5": m["omega_over_omega_alpha"][k],
              "qbar_flutter": s["qbar_flutter"], "omega_flutter_over_omega_alpha": s["omega_flutter_over_omega_alpha"]}
    history = os.path.join(out, DOMAINS[domain]["stem"] + ".csv")
    with open(os.path.join(tm_dir, "history.csv")) as f, open(history, "w", newline="") as g:
        w = csv.writer(g, lineterminator="\n")
        w.writerow(["t", "tau", "q1", "q2"])
        for r in csv.DictReader(f):
            w.writerow([r["t"], r["tau"], r["q1"], r["q2"]])
    return history, linear


def main():
    domain = option("--domain", "plain100")
    if domain not in DOMAINS:
        print(f"far_field_time_marching.py: --domain {domain}: expected one of {', '.join(DOMAINS)}", file=sys.stderr)
        return 2
    d = DOMAINS[domain]
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a != domain]
    exe, src, out = args[:3]
    os.makedirs(out, exist_ok=True)
    ref = os.path.join(src, "verification", "linear_flutter", "reference")
    if "--run" in sys.argv:
        history, linear = rerun(exe, src, out, domain)
    else:
        history = os.path.join(ref, d["stem"] + ".csv")
        with open(os.path.join(ref, d["stem"] + ".json")) as f:
            linear = json.load(f)["linear"]
    s_lin, w_lin = linear["sigma1_at_qbar_0.5"], linear["omega1_at_qbar_0.5"]
    print(f"linear, {d['label']}, Qbar 0.5: sigma1/w_a {s_lin:+.6f}, w1/w_a {w_lin:.6f}")
    fits, failures = [], []
    for signal in ("q1", "q2"):
        for start in (5, 10):
            fit = identify(exe, history, signal, start)
            mode = min(fit["modes"], key=lambda m: abs(m["omega_over_omega_alpha"] - w_lin))
            s, w = mode["sigma_over_omega_alpha"], mode["omega_over_omega_alpha"]
            fits.append({"signal": signal, "from_tau": start, "sigma1": s, "omega1": w,
                         "relative_residual": fit["relative_residual"]})
            checked = fit["relative_residual"] <= FIT_RESIDUAL
            fits[-1]["checked"] = checked
            print(f"transient, {signal} from tau {start:>2}: sigma1/w_a {s:+.6f} ({s - s_lin:+.1e}), "
                  f"w1/w_a {w:.6f} ({w / w_lin - 1:+.1e} relative), fit residual {fit['relative_residual']:.1e}"
                  + ("" if checked else " (not two damped sinusoids: not checked)"))
            if not checked:
                continue
            if abs(s - s_lin) > SIGMA_TOL:
                failures.append(f"{signal} from tau {start}: sigma differs by {s - s_lin:+.2e}")
            if abs(w / w_lin - 1) > OMEGA_TOL:
                failures.append(f"{signal} from tau {start}: omega differs by {w / w_lin - 1:+.2e}")
    if sum(f["checked"] for f in fits) < 2:
        failures.append("fewer than two fits with a relative residual at most 1 %")
    with open(os.path.join(out, "far_field_time_marching.json"), "w") as f:
        json.dump({"linear": linear, "fits": fits, "failures": failures}, f, indent=1)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(history) as f:
        rows = list(csv.DictReader(f))
    tau = [float(r["tau"]) for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for a, sig in zip(ax, ("q1", "q2")):
        a.plot(tau, [float(r[sig]) for r in rows], "k-", lw=0.8)
        a.set_xlabel("tau = omega_alpha t")
        a.set_ylabel(sig)
    best = fits[0]
    ax[0].set_title(f"{d['label']}, Qbar 0.5: transient sigma1 {best['sigma1']:+.5f}, linear {s_lin:+.5f}", fontsize=9)
    ax[1].set_title(f"omega1: transient {best['omega1']:.5f}, linear {w_lin:.5f} (omega_alpha)", fontsize=9)
    fig.suptitle(f"Isogai Case A, NACA 0012, M 0.8, {d['title']}: monolithic implicit, qdot(0) = [0.02, 1e-4]",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "far_field_time_marching.png"), dpi=110)
    for msg in failures:
        print("FAIL:", msg)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
