#!/usr/bin/env python3
"""Verification: linear flutter (aeromol flutter) against time marching, Isogai Case A on NACA 0012, M 0.8.

usage: run.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ] [--far-field-chords D] [--qbar 0.2,0.5,0.8]
              [--duration T]
       (default 81 25, the model's 15 chords, Qbar 0.2, 0.5, 0.8; mode 1's transients T = 300 c/a_inf,
       the others 80)

1. `aeromol flutter` on the mesh: root locus at Qbar 0.2, 0.5, 0.8 (every branch) and the flutter point.
2. Monolithic fully implicit transients (ESDIRK3) at the same Qbar, small amplitude (mode i started
   with dq_i/dt(0) = 0.02, 1/100 of the paper's mode-1 start, the other mode with 1/100 of that),
   at dt 0.1 and 0.05; sigma and omega of mode i from the modal identification of q_i (two damped sinusoids from tau = 5; the fitted mode
   nearest the linear frequency), Richardson-extrapolated to dt -> 0 with order 3. Mode 1's runs last
   T = 300 c/a_inf (--duration; about 13 periods): in 80 (3.4 periods) the weakly damped fluid content
   near its frequency has not decayed and biases the fit by up to 3e-4 (81x25) and 7e-4 (159x49), more
   than the bound (docs/verification.md). Mode 2 (damped 10x faster) and the paper's start last 80.
3. The same transient at the paper's amplitude (initial_velocity = [2, 0.01]) at dt 0.1: how far the
   finite-amplitude damping is from the linear one.
Checks (the issue's bounds): |sigma_lin - sigma_dt->0| <= 2e-4 omega_alpha and
|omega_lin - omega_dt->0| / omega <= 0.2 % for both modes at every Qbar.
Writes OUT_DIR/linear_flutter.{json,csv,png}."""
import csv, json, math, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

QBAR = [0.2, 0.5, 0.8]


DURATION = 300.0  # mode 1's small-amplitude runs
SHORT = 80.0       # the others


def transient(exe, case, out, mesh, qbar, dt, velocity, duration):
    tag = "" if duration == SHORT else f"_T{duration:g}"
    d = os.path.join(out, f"transient_q{qbar}_dt{dt}_v{velocity[0]}_{velocity[1]}{tag}")
    if not os.path.exists(os.path.join(d, "summary.json")):
        subprocess.run([exe, "run", case, "-q", "--out", d] + mesh +
                       ["--set", "coupling.scheme=monolithic-implicit", "--set", f"aeroelastic.qbar={qbar}",
                        "--set", f"aeroelastic.dt={dt}", "--set", f"aeroelastic.duration={duration:g}",
                        "--set", f"aeroelastic.initial_velocity={velocity[0]},{velocity[1]}",
                        "--set", "analysis.threads=1", "--set", "output.vtk=false"], check=True)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    ident = s["identification"]
    return [ident[f"q{i}"].get("modes", []) for i in (1, 2)], s["march_wall_seconds"]


def nearest(modes, omega):
    return min(modes, key=lambda m: abs(m["omega_over_omega_alpha"] - omega))


def option(args, name, default):
    if name not in args:
        return default
    k = args.index(name)
    value = args[k + 1]
    del args[k:k + 2]
    return value


def main():
    global QBAR, DURATION
    args = sys.argv[1:]
    chords = option(args, "--far-field-chords", None)
    DURATION = float(option(args, "--duration", f"{DURATION:g}"))
    QBAR = [float(q) for q in option(args, "--qbar", "0.2,0.5,0.8").split(",")]
    exe, src, out = args[:3]
    ni, nj = (int(args[3]), int(args[4])) if len(args) > 4 else (81, 25)
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "isogai_case_a.toml")
    mesh = ["--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}"]
    if chords is not None:
        mesh += ["--set", f"mesh.far_field_chords={chords}"]
    fl = os.path.join(out, "flutter")
    step = QBAR[1] - QBAR[0] if len(QBAR) > 1 else 0.3
    subprocess.run([exe, "flutter", case, "-q", "--out", fl] + mesh +
                   ["--set", f"flutter.qbar_first={QBAR[0]}", "--set", f"flutter.qbar_last={QBAR[-1]}",
                    "--set", f"flutter.qbar_step={step}"], check=True)
    with open(os.path.join(fl, "flutter.json")) as f:
        lin = json.load(f)
    # The full locus for the plot (reduced model, 0.1 ... 1).
    fl_full = os.path.join(out, "flutter_locus")
    subprocess.run([exe, "flutter", case, "-q", "--out", fl_full] + mesh +
                   ["--set", "flutter.qbar_step=0.025", "--set", "flutter.arnoldi_check=false"], check=True)
    with open(os.path.join(fl_full, "flutter.json")) as f:
        locus = json.load(f)
    # Small amplitude, one start per mode (that mode's velocity 0.02, the other's 1/100 of it: the
    # heavily damped mode 2 is identified only where it dominates its signal), and the paper's start.
    small = [(0.02, 0.0001), (0.0002, 0.02)]
    jobs = [(q, dt, v) for q in QBAR for dt in (0.1, 0.05) for v in small] + [(q, 0.1, (2.0, 0.01)) for q in QBAR]
    length = {v: DURATION if v == small[0] else SHORT for v in small + [(2.0, 0.01)]}
    # Longest first, so that the two workers finish together.
    order = sorted(jobs, key=lambda j: -length[j[2]] / j[1])
    with ThreadPoolExecutor(max_workers=2) as pool:
        res = dict(zip(order, pool.map(lambda j: transient(exe, case, out, mesh, *j, length[j[2]]), order)))
    rows, ok = [], True
    for k, q in enumerate(QBAR):
        for b, mode in enumerate(lin["modes"]):
            sl, wl = mode["sigma_over_omega_alpha"][k], mode["omega_over_omega_alpha"][k]
            # Mode b from the fit of q_b (the signal it dominates), the fitted mode nearest in frequency.
            m1 = nearest(res[(q, 0.1, small[b])][0][b], wl)
            m2 = nearest(res[(q, 0.05, small[b])][0][b], wl)
            mb = nearest(res[(q, 0.1, (2.0, 0.01))][0][b], wl)
            # Richardson with the design order 3 of ESDIRK3.
            s0 = m2["sigma_over_omega_alpha"] + (m2["sigma_over_omega_alpha"] - m1["sigma_over_omega_alpha"]) / 7.0
            w0 = m2["omega_over_omega_alpha"] + (m2["omega_over_omega_alpha"] - m1["omega_over_omega_alpha"]) / 7.0
            ds, dw = abs(sl - s0), abs(wl - w0) / w0
            good = ds <= 2e-4 and dw <= 2e-3
            ok = ok and good
            rows.append({"qbar": q, "mode": b + 1, "sigma_linear": sl, "omega_linear": wl,
                         "sigma_dt0.1": m1["sigma_over_omega_alpha"], "sigma_dt0.05": m2["sigma_over_omega_alpha"],
                         "sigma_dt0": s0, "omega_dt0": w0, "sigma_error": ds, "omega_relative_error": dw,
                         "sigma_paper_amplitude_dt0.1": mb["sigma_over_omega_alpha"],
                         "omega_paper_amplitude_dt0.1": mb["omega_over_omega_alpha"], "within_bounds": good})
            print(f"Qbar {q} mode {b + 1}: linear sigma {sl:+.5f} w {wl:.5f}; transient dt->0 sigma {s0:+.5f} "
                  f"w {w0:.5f} (|dsigma| {ds:.1e}, |dw|/w {dw:.1e}){'' if good else '  OUTSIDE BOUNDS'}; "
                  f"paper amplitude sigma {mb['sigma_over_omega_alpha']:+.5f}")
    with open(os.path.join(out, "linear_flutter.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    summary = {"mesh": f"{ni}x{nj}", "far_field_chords": float(chords) if chords else 15.0,
               "transient_duration_mode_1": DURATION, "transient_duration_others": SHORT,
               "qbar_flutter_linear": lin.get("qbar_flutter"),
               "omega_flutter_linear": lin.get("omega_flutter_over_omega_alpha"),
               "linear_wall_seconds": lin["wall_seconds"], "points": rows, "all_within_bounds": ok}
    with open(os.path.join(out, "linear_flutter.json"), "w") as f:
        json.dump(summary, f, indent=2)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for b, mode in enumerate(locus["modes"]):
        ax[b].plot(mode["qbar"], mode["sigma_over_omega_alpha"], "-", label="linear (aeromol flutter)")
        pts = [r for r in rows if r["mode"] == b + 1]
        ax[b].plot([r["qbar"] for r in pts], [r["sigma_dt0"] for r in pts], "o", label="transient, small amplitude, dt->0")
        ax[b].plot([r["qbar"] for r in pts], [r["sigma_paper_amplitude_dt0.1"] for r in pts], "s", mfc="none",
                   label="transient, paper's amplitude, dt 0.1")
        ax[b].axhline(0.0, color="k", lw=0.6)
        ax[b].set_xlabel("Qbar")
        ax[b].set_ylabel("sigma / omega_alpha")
        ax[b].set_title(f"Isogai A, M 0.8, {ni}x{nj}, {chords or 15} chords: mode {b + 1}", fontsize=10)
        ax[b].grid(True, lw=0.3)
    if locus.get("qbar_flutter") is not None:
        ax[0].plot([locus["qbar_flutter"]], [0.0], "r*", ms=12,
                   label=f"linear flutter Qbar {locus['qbar_flutter']:.4f}, w/w_a {locus['omega_flutter_over_omega_alpha']:.4f}")
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "linear_flutter.png"), dpi=120)
    print(f"linear flutter Qbar {lin.get('qbar_flutter')} ({lin['wall_seconds']:.1f} s); all within bounds: {ok}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
