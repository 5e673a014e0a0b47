#!/usr/bin/env python3
"""Paper Fig. 4: real and imaginary parts of A11, A21, A12, A22 vs k from pulse/rigid,
pulse/deforming and harmonic/deforming runs (any of them may be missing).

usage: plot_fig4.py OUT_DIR [--pulse-rigid DIR] [--pulse-deforming DIR] [--harmonic DIR]
Reads DIR/transfer_<mode>.csv (pulse curves) and DIR/gaf.csv (tabulated points); writes
OUT_DIR/fig4.png and prints the differences the issue asks for: pulse-deforming vs pulse-rigid and
pulse vs harmonic, as a percentage of max |A_ij| over k."""
import argparse, csv, os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_gaf(d):
    rows = list(csv.DictReader(open(os.path.join(d, "gaf.csv"))))
    out = {}
    for r in rows:
        j = int(float(r["mode"]))
        out.setdefault(j, []).append((float(r["k"]), complex(float(r["A1j_re"]), float(r["A1j_im"])),
                                      complex(float(r["A2j_re"]), float(r["A2j_im"]))))
    return out


def read_transfer(d, mode):
    p = os.path.join(d, f"transfer_{mode}.csv")
    if not os.path.exists(p):
        return None
    rows = [r for r in csv.DictReader(open(p)) if float(r["k"]) <= 1.05]
    return ([float(r["k"]) for r in rows], [complex(float(r["A1j_re"]), float(r["A1j_im"])) for r in rows],
            [complex(float(r["A2j_re"]), float(r["A2j_im"])) for r in rows])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--pulse-rigid")
    ap.add_argument("--pulse-deforming")
    ap.add_argument("--harmonic")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    fig, axes = plt.subplots(2, 4, figsize=(18, 8))
    modes = {1: "plunge", 2: "pitch"}
    sets = [("pulse, rigid mesh", a.pulse_rigid, "b-"), ("pulse, deforming mesh", a.pulse_deforming, "r--"),
            ("harmonic, deforming mesh", a.harmonic, "ko")]
    tables = {}
    for label, d, style in sets:
        if not d:
            continue
        g = read_gaf(d)
        tables[label] = g
        for j, mode in modes.items():
            tr = read_transfer(d, mode) if "pulse" in label else None
            for i in (1, 2):
                col = (j - 1) * 2 + (i - 1)
                if tr:
                    k, A1, A2 = tr
                    A = A1 if i == 1 else A2
                    axes[0, col].plot(k, [x.real for x in A], style, lw=1, label=label)
                    axes[1, col].plot(k, [x.imag for x in A], style, lw=1, label=label)
                elif j in g:
                    k = [r[0] for r in g[j]]
                    A = [r[1] if i == 1 else r[2] for r in g[j]]
                    axes[0, col].plot(k, [x.real for x in A], style, label=label)
                    axes[1, col].plot(k, [x.imag for x in A], style, label=label)
                axes[0, col].set_title(f"A{i}{j}")
    for ax in axes.flat:
        ax.set_xlabel("k")
        ax.grid(True, lw=0.3)
    axes[0, 0].set_ylabel("real part")
    axes[1, 0].set_ylabel("imaginary part")
    for ax in axes[0]:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
            break
    fig.suptitle("Generalized aerodynamic forces, NACA 0012 (paper Fig. 4)")
    fig.savefig(os.path.join(a.out, "fig4.png"), dpi=100, bbox_inches="tight")

    def compare(x, y, name):
        if x not in tables or y not in tables:
            return
        for j in modes:
            if j not in tables[x] or j not in tables[y]:
                continue
            for i in (1, 2):
                ax = {r[0]: (r[1] if i == 1 else r[2]) for r in tables[x][j]}
                ay = {r[0]: (r[1] if i == 1 else r[2]) for r in tables[y][j]}
                ks = sorted(set(ax) & set(ay))
                if not ks:
                    continue
                scale = max(abs(v) for v in list(ax.values()) + list(ay.values()))
                worst = max(abs(ax[k] - ay[k]) for k in ks) / scale
                print(f"{name}: A{i}{j}: max difference {100 * worst:.2f} % of max |A{i}{j}| over k = {ks}")

    compare("pulse, deforming mesh", "pulse, rigid mesh", "pulse-deforming vs pulse-rigid")
    compare("pulse, deforming mesh", "harmonic, deforming mesh", "pulse vs harmonic")
    print("wrote", os.path.join(a.out, "fig4.png"))


if __name__ == "__main__":
    main()
