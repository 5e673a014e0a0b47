#!/usr/bin/env python3
"""Verification: linear frequency-domain GAFs (aeromol flutter, gaf_plunge_pitch.csv) against the
time-domain harmonic and pulse GAFs of Fig. 4 (NACA 0012, M 0.8, 159x49, plunge and pitch about
the quarter chord; reference data in verification/gaf/reference/).

usage: compare_linear.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ]   (default 159 49: the references' mesh;
on another mesh the differences are reported, not checked)

One `aeromol flutter` run of Isogai Case A at M 0.8 (the same flow, scheme and spring mesh as the
forced runs) writes A_ij(k) from (i k 2M I - J_ff)^-1 at the harmonic runs' k and a dense k list.
Check (the issue's, "at small amplitude"): |A_lin - A_harmonic| <= 1 % of max_k |A_ij| for every
A_ij at every harmonic k > 0, against the small-amplitude harmonic runs (0.001 chord, 0.01 deg,
stage tolerances rtol 1e-8, atol 1e-11: gaf_h159_small.csv), with the linear A22 converted from the
generalized force to the moment (see T below). k -> 0: the LFD at k = 1e-5 against the steady
derivatives, which this script computes (two steady solutions on the statically displaced meshes,
0.001 chord and 0.01 deg), checked to the same bound. The shipped harmonic runs (0.01 chord, 0.1
deg, default tolerances: gaf_h159.csv) and the pulse GAFs are compared and reported, not checked:
at their amplitude the plunge at k = 1 is an effective incidence of 1.15 deg, and the 0.1 deg
steady derivative is 4 % below the small-amplitude one (docs/verification.md).
Writes OUT_DIR/gaf_linear.{csv,json,png}."""
import csv, json, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
BOUND = 0.01


def read_gaf(path):
    """{(mode, k): (A1j, A2j)} from a gaf.csv-format file."""
    out = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            out[(int(float(r["mode"])), float(r["k"]))] = (complex(float(r["A1j_re"]), float(r["A1j_im"])),
                                                           complex(float(r["A2j_re"]), float(r["A2j_im"])))
    return out


def pressure_virial(surface_csv, pivot):
    """-∮ Cp n.(x - pivot) ds over the wall, from the face centres of surface.csv (closed loop,
    normals and lengths from central differences of the centres)."""
    with open(surface_csv) as f:
        r = list(csv.DictReader(f))
    x = [float(a["x"]) for a in r]
    y = [float(a["y"]) for a in r]
    cp = [float(a["cp"]) for a in r]
    n = len(x)
    tx = [(x[(i + 1) % n] - x[i - 1]) / 2 for i in range(n)]
    ty = [(y[(i + 1) % n] - y[i - 1]) / 2 for i in range(n)]
    nx, ny = ty, [-v for v in tx]
    if sum(nx[i] * x[i] + ny[i] * y[i] for i in range(n)) < 0:  # outward: ∮ n.x ds = 2 area > 0
        nx, ny = [-v for v in nx], [-v for v in ny]
    return -sum(cp[i] * (nx[i] * (x[i] - pivot) + ny[i] * y[i]) for i in range(n))


def main():
    exe, src, out = sys.argv[1:4]
    ni, nj = (int(sys.argv[4]), int(sys.argv[5])) if len(sys.argv) > 5 else (159, 49)
    os.makedirs(out, exist_ok=True)
    ks = sorted(set([1e-5, 0.002, 0.01, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9, 1.0]))
    # The references are on 159x49: on another mesh the differences are reported, not checked. The
    # run folders carry the mesh, so that a rerun on another mesh does not pick up these.
    checked = (ni, nj) == (159, 49)
    tag = f"{ni}x{nj}"
    d = os.path.join(out, f"flutter_{tag}")
    if not os.path.exists(os.path.join(d, "gaf_plunge_pitch.csv")):
        subprocess.run([exe, "flutter", os.path.join(src, "models", "isogai_case_a.toml"), "-q", "--out", d,
                        "--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}",
                        "--set", "flutter.gaf_reduced_frequencies=" + ",".join(f"{k:g}" for k in ks),
                        "--set", "flutter.arnoldi_check=false", "--set", "flutter.sensitivities=false",
                        "--set", "flutter.classical=false"], check=True)
    lin = read_gaf(os.path.join(d, "gaf_plunge_pitch.csv"))
    # The two define the pitch moment differently. The linear GAF is the generalized force of the
    # pitch mode, -∮ Cp n . d2 ds, with the mode's displacement field d2 fixed (the modal model of
    # the aeroelastic runs); its derivative at the steady pressure has the term
    # T = -∮ Cp0 n0 . (x0 - x_p) ds (n rotates, d2 does not). The forced runs' CM is the moment of the
    # rotated body, which a rigid rotation at fixed pressure leaves unchanged. So
    # A22(CM) = A22(generalized force) - T. T from the steady surface pressure on the same mesh.
    st = os.path.join(out, f"steady_{tag}")
    if not os.path.exists(os.path.join(st, "surface.csv")):
        subprocess.run([exe, "run", os.path.join(src, "models", "naca0012_steady.toml"), "-q", "--out", st,
                        "--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}", "--set", "output.vtk=false"], check=True)
    T = pressure_virial(os.path.join(st, "surface.csv"), 0.25)
    print(f"T = -∮ Cp0 n0.(x0 - x_c/4) ds = {T:.5f} (subtracted from the linear A22)")
    lin = {key: (a1, a2 - T if key[0] == 2 else a2) for key, (a1, a2) in lin.items()}
    ref = os.path.join(HERE, "reference")
    harmonic = read_gaf(os.path.join(ref, "gaf_h159_small.csv"))
    # k -> 0: the steady derivatives at small amplitude, from the forced analysis' k = 0 (two steady
    # solutions on the statically displaced deforming mesh, central difference).
    for mode, keyset in ((1, ["motion.mode=plunge", "motion.plunge_amplitude=0.001"]),
                         (2, ["motion.mode=pitch", "motion.pitch_amplitude_deg=0.01"])):
        sd = os.path.join(out, f"steady_derivative_{mode}_{tag}")
        if not os.path.exists(os.path.join(sd, "gaf.csv")):
            cmd = [exe, "run", os.path.join(src, "models", "naca0012_harmonic.toml"), "-q", "--out", sd,
                   "--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}", "--set", "motion.reduced_frequencies=0",
                   "--set", "output.vtk=false"]
            for kv in keyset:
                cmd += ["--set", kv]
            subprocess.run(cmd, check=True)
        harmonic.update({key: v for key, v in read_gaf(os.path.join(sd, "gaf.csv")).items() if key[1] == 0})
    shipped = read_gaf(os.path.join(ref, "gaf_h159.csv"))
    pulses = {"pulse, deforming": {**read_gaf(os.path.join(ref, "gaf_pl159d.csv")), **read_gaf(os.path.join(ref, "gaf_p159d.csv"))},
              "pulse, rigid": {**read_gaf(os.path.join(ref, "gaf_pl159r.csv")), **read_gaf(os.path.join(ref, "gaf_p159r.csv"))}}
    kmin = min(k for (_, k) in lin)
    rows, ok, worst = [], True, {}
    for (mode, k), (a1h, a2h) in sorted(harmonic.items()):
        kl = k if k > 0 else kmin
        a1l, a2l = lin[(mode, kl)]
        for i, (al, ah) in enumerate(((a1l, a1h), (a2l, a2h)), start=1):
            name = f"A{i}{mode}"
            scale = max(abs(v[i - 1]) for (m, kk), v in harmonic.items() if m == mode)
            rel = abs(al - ah) / scale
            passed = rel <= BOUND or not checked
            ok &= passed
            worst[name] = max(worst.get(name, 0.0), rel)
            rows.append({"A": name, "k_harmonic": k, "k_linear": kl, "linear_re": al.real, "linear_im": al.imag,
                         "harmonic_re": ah.real, "harmonic_im": ah.imag, "difference_of_max": rel, "pass": passed})
            print(f"{name} k {k:5.3f}: linear {al.real:+8.4f}{al.imag:+8.4f}i  harmonic {ah.real:+8.4f}{ah.imag:+8.4f}i"
                  f"  |diff| {100 * rel:5.2f} % of max|A|{'' if passed else '  OUTSIDE'}")
    pulse_diff = {}
    for label, p in [("harmonic, shipped amplitudes", shipped)] + list(pulses.items()):
        for (mode, k), (b1, b2) in p.items():
            if (mode, k) not in lin:
                continue
            a1l, a2l = lin[(mode, k)]
            for i, (al, ap) in enumerate(((a1l, b1), (a2l, b2)), start=1):
                scale = max(abs(v[i - 1]) for (m, kk), v in harmonic.items() if m == mode)
                key = f"{label} A{i}{mode}"
                pulse_diff[key] = max(pulse_diff.get(key, 0.0), abs(al - ap) / scale)
    for key, v in sorted(pulse_diff.items()):
        print(f"linear vs {key}: largest difference {100 * v:.2f} % of max|A| (not checked)")
    with open(os.path.join(out, "gaf_linear.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "gaf_linear.json"), "w") as f:
        json.dump({"mesh": [ni, nj], "bound_of_max": BOUND, "pressure_virial_T": T, "linear_k_for_k0": kmin,
                   "largest_difference_of_max": worst, "reported_largest_difference_of_max": pulse_diff, "pass": ok, "rows": rows}, f, indent=1)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for mode in (1, 2):
        for i in (1, 2):
            ax = axes[i - 1][mode - 1]
            kk = sorted(k for (m, k) in lin if m == mode)
            for part, style in ((lambda z: z.real, "-"), (lambda z: z.imag, "--")):
                ax.plot(kk, [part(lin[(mode, k)][i - 1]) for k in kk], "k" + style, label="linear (LFD)")
                hk = sorted(k for (m, k) in harmonic if m == mode)
                ax.plot(hk, [part(harmonic[(mode, k)][i - 1]) for k in hk], "o", color="C0",
                        label="harmonic, small amplitude (k = 0: steady)")
                sk = sorted(k for (m, k) in shipped if m == mode)
                ax.plot(sk, [part(shipped[(mode, k)][i - 1]) for k in sk], "s", mfc="none", color="C3",
                        label="harmonic, shipped amplitude")
                for c, (label, p) in zip(("C1", "C2"), pulses.items()):
                    pk = sorted(k for (m, k) in p if m == mode)
                    ax.plot(pk, [part(p[(mode, k)][i - 1]) for k in pk], "x", color=c, label=label)
            ax.set_title(f"A{i}{mode} (solid: real, dashed: imaginary)")
            ax.set_xlabel("k")
            handles, labels = ax.get_legend_handles_labels()
            ax.legend(handles[:5], labels[:5], fontsize=7)
    fig.suptitle(f"NACA 0012 M 0.8 {ni}x{nj}: linear frequency-domain GAFs vs harmonic and pulse runs (Fig. 4)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gaf_linear.png"), dpi=100)
    if not checked:
        print(f"the references are on 159x49, this run on {tag}: reported, not checked")
    print("PASS" if ok else "FAIL", f"(bound {100 * BOUND:g} % of max|A_ij|)")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
