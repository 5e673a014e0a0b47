#!/usr/bin/env python3
"""Verification: linear frequency-domain GAFs (aeromol flutter, gaf_plunge_pitch.csv) against the
time-domain harmonic and pulse GAFs of Fig. 4 (NACA 0012, M 0.8, 159x49, plunge and pitch about
the quarter chord; reference data in verification/gaf/reference/).

usage: compare_linear.py AEROMOL_BIN SOURCE_DIR OUT_DIR [NI NJ]   (default 159 49: the references' mesh)

One `aeromol flutter` run of Isogai Case A at M 0.8 (the same flow, scheme and spring mesh as the
forced runs) writes A_ij(k) from (i k 2M I - J_ff)^-1 at the harmonic runs' k and a dense k list.
Check (the issue's): |A_lin - A_harmonic| <= 1 % of max_k |A_ij| for every A_ij at every harmonic k
(k = 0: the steady derivative against the LFD at the smallest k). The pulse GAFs are compared and
reported, not checked. Writes OUT_DIR/gaf_linear.{csv,json,png}."""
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


def main():
    exe, src, out = sys.argv[1:4]
    ni, nj = (int(sys.argv[4]), int(sys.argv[5])) if len(sys.argv) > 5 else (159, 49)
    os.makedirs(out, exist_ok=True)
    ks = sorted(set([0.002, 0.01, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9, 1.0]))
    d = os.path.join(out, "flutter")
    if not os.path.exists(os.path.join(d, "gaf_plunge_pitch.csv")):
        subprocess.run([exe, "flutter", os.path.join(src, "models", "isogai_case_a.toml"), "-q", "--out", d,
                        "--set", f"mesh.ni={ni}", "--set", f"mesh.nj={nj}",
                        "--set", "flutter.gaf_reduced_frequencies=" + ",".join(f"{k:g}" for k in ks),
                        "--set", "flutter.arnoldi_check=false", "--set", "flutter.sensitivities=false",
                        "--set", "flutter.classical=false"], check=True)
    lin = read_gaf(os.path.join(d, "gaf_plunge_pitch.csv"))
    ref = os.path.join(HERE, "reference")
    harmonic = read_gaf(os.path.join(ref, "gaf_h159.csv"))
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
            passed = rel <= BOUND or (mode == 1 and k == 0)  # plunge at k = 0: both vanish
            ok &= passed
            worst[name] = max(worst.get(name, 0.0), rel)
            rows.append({"A": name, "k_harmonic": k, "k_linear": kl, "linear_re": al.real, "linear_im": al.imag,
                         "harmonic_re": ah.real, "harmonic_im": ah.imag, "difference_of_max": rel, "pass": passed})
            print(f"{name} k {k:5.3f}: linear {al.real:+8.4f}{al.imag:+8.4f}i  harmonic {ah.real:+8.4f}{ah.imag:+8.4f}i"
                  f"  |diff| {100 * rel:5.2f} % of max|A|{'' if passed else '  OUTSIDE'}")
    pulse_diff = {}
    for label, p in pulses.items():
        for (mode, k), (b1, b2) in p.items():
            if (mode, k) not in lin:
                continue
            a1l, a2l = lin[(mode, k)]
            for i, (al, ap) in enumerate(((a1l, b1), (a2l, b2)), start=1):
                scale = max(abs(v[i - 1]) for (m, kk), v in harmonic.items() if m == mode)
                key = f"{label} A{i}{mode}"
                pulse_diff[key] = max(pulse_diff.get(key, 0.0), abs(al - ap) / scale)
    for key, v in sorted(pulse_diff.items()):
        print(f"linear vs {key}: largest difference {100 * v:.2f} % of max|A| over k = 0.125 ... 1")
    with open(os.path.join(out, "gaf_linear.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "gaf_linear.json"), "w") as f:
        json.dump({"mesh": [ni, nj], "bound_of_max": BOUND, "largest_difference_of_max": worst,
                   "pulse_largest_difference_of_max": pulse_diff, "pass": ok, "rows": rows}, f, indent=1)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for mode in (1, 2):
        for i in (1, 2):
            ax = axes[i - 1][mode - 1]
            kk = sorted(k for (m, k) in lin if m == mode)
            for part, style in ((lambda z: z.real, "-"), (lambda z: z.imag, "--")):
                ax.plot(kk, [part(lin[(mode, k)][i - 1]) for k in kk], "k" + style, label="linear (LFD)")
                hk = sorted(k for (m, k) in harmonic if m == mode)
                ax.plot(hk, [part(harmonic[(mode, k)][i - 1]) for k in hk], "o", mfc="none", color="C0",
                        label="harmonic")
                for c, (label, p) in zip(("C1", "C2"), pulses.items()):
                    pk = sorted(k for (m, k) in p if m == mode)
                    ax.plot(pk, [part(p[(mode, k)][i - 1]) for k in pk], "x", color=c, label=label)
            ax.set_title(f"A{i}{mode} (solid: real, dashed: imaginary)")
            ax.set_xlabel("k")
            handles, labels = ax.get_legend_handles_labels()
            ax.legend(handles[:4], labels[:4], fontsize=7)
    fig.suptitle(f"NACA 0012 M 0.8 {ni}x{nj}: linear frequency-domain GAFs vs harmonic and pulse runs (Fig. 4)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gaf_linear.png"), dpi=100)
    print("PASS" if ok else "FAIL", f"(bound {100 * BOUND:g} % of max|A_ij|)")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
