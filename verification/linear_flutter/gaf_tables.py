#!/usr/bin/env python3
"""Verification: p-k and g on GAF tables from pulse runs and from the linear model (issue 15 item 4)

usage: gaf_tables.py AEROMOL_BIN SOURCE_DIR OUT_DIR

Isogai Case A on NACA 0012, M 0.8, the default 159x49 mesh (15 chords). `aeromol flutter` with
flutter.gaf_tables runs the p-k and g methods on tables alone, without a flow solve:
1. the linear analysis' own GAF table (gaf_table.csv: 1201 frequencies of Gamma in the modes) read
   back: p-k must give the eigenvalue method's flutter point (checked: 1e-4 in Qbar_f and in
   omega_f/omega_alpha); then every 5th, 10th, 20th and 40th row of it: how fine a table p-k needs;
2. the linear frequency-domain GAFs of plunge and pitch (gaf_plunge_pitch.csv of the same run) at
   the pulse tables' reduced frequencies (spacing 0.038);
3. the pulse runs' transfer functions of Fig. 4 (verification/gaf/reference/transfer_{plunge,pitch}_
   {rigid,deforming}.csv, `models/naca0012_pulse.toml`, 0.01 chord and 0.1 deg pulses);
4. which of the four A_ij carries the pulse tables' difference from 2: the table of 2 with one
   entry replaced by the deforming-mesh pulse's.
2-4 are reported against the eigenvalues, not held to them. Writes OUT_DIR/gaf_tables.{csv,json,png}.
Exit 1 if check 1 fails."""
import csv, json, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ENTRIES = [("A11", "plunge", "A1j"), ("A21", "plunge", "A2j"), ("A12", "pitch", "A1j"), ("A22", "pitch", "A2j")]


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def flutter(exe, case, out, sets):
    args = [exe, "flutter", case, "-q", "--out", out]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)
    with open(os.path.join(out, "flutter.json")) as f:
        return json.load(f)


def write_plunge_pitch(path, plunge, pitch):
    """gaf.csv's format from {k: (A1j, A2j)} per mode."""
    with open(path, "w") as f:
        f.write("k,mode,A1j_re,A1j_im,A2j_re,A2j_im\n")
        for mode, table in ((1, plunge), (2, pitch)):
            for k in sorted(table):
                a1, a2 = table[k]
                f.write(f"{k!r},{mode},{a1.real!r},{a1.imag!r},{a2.real!r},{a2.imag!r}\n")


def by_k(rows, mode=None):
    out = {}
    for r in rows:
        if mode is not None and int(float(r["mode"])) != mode:
            continue
        out[round(float(r["k"]), 9)] = (complex(float(r["A1j_re"]), float(r["A1j_im"])),
                                        complex(float(r["A2j_re"]), float(r["A2j_im"])))
    return out


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    exe, src, out = sys.argv[1:]
    os.makedirs(out, exist_ok=True)
    case = os.path.join(src, "models", "isogai_case_a.toml")
    ref = os.path.join(src, "verification", "gaf", "reference")
    # The root locus starts at Qbar 0.25: mode 2's wind-off frequency there is k 1.38, inside the
    # pulse tables (k <= 1.4956); at Qbar 0.1 it is k 2.19.
    base = ["flutter.qbar_first=0.25"]
    pitch_rows = read_rows(os.path.join(ref, "transfer_pitch_rigid.csv"))
    ks = [r["k"] for r in pitch_rows if float(r["k"]) > 0]  # k = 0 is singular for the linear GAFs
    lin_dir = os.path.join(out, "linear")
    path = os.path.join(lin_dir, "flutter.json")
    if os.path.exists(path):
        with open(path) as f:
            lin = json.load(f)
    else:
        lin = flutter(exe, case, lin_dir, base + ["flutter.gaf_reduced_frequencies=" + ",".join(ks)])
    results = [{"table": "eigenvalues of the coupled Jacobian", "qbar_flutter": lin["qbar_flutter"],
                "omega_flutter_over_omega_alpha": lin["omega_flutter_over_omega_alpha"], "dir": lin_dir}]
    linear_table = os.path.join(lin_dir, "gaf_plunge_pitch.csv")
    runs = [("p-k, linear GAF table of the run (1201 frequencies)", [os.path.join(lin_dir, "gaf_table.csv")])]
    with open(os.path.join(lin_dir, "gaf_table.csv")) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    keep = [i for i, c in enumerate(header) if "dgamma" not in c]  # a table as from elsewhere: Gamma only
    for every in (5, 10, 20, 40):
        p = os.path.join(out, f"gaf_table_every_{every}.csv")
        with open(p, "w") as f:
            for n, line in enumerate(lines):
                if n == 0 or (n - 1) % every == 0:
                    v = line.split(",")
                    f.write(",".join(v[i] for i in keep) + "\n")
        dk = float(lines[1 + every].split(",")[1]) - float(lines[1].split(",")[1])
        runs.append((f"p-k, every {every}th frequency of it (dk {dk:.4f})", [p]))
    runs.append(("p-k, linear plunge/pitch GAFs at the pulse k (dk 0.038)", [linear_table]))
    for mesh in ("rigid", "deforming"):
        runs.append((f"p-k, pulse GAFs, {mesh} mesh",
                     [os.path.join(ref, f"transfer_plunge_{mesh}.csv"), os.path.join(ref, f"transfer_pitch_{mesh}.csv")]))
    # One entry of the linear table replaced by the deforming-mesh pulse's.
    lin_rows = read_rows(linear_table)
    lin_plunge, lin_pitch = by_k(lin_rows, 1), by_k(lin_rows, 2)
    pulse = {"plunge": by_k(read_rows(os.path.join(ref, "transfer_plunge_deforming.csv"))),
             "pitch": by_k(read_rows(os.path.join(ref, "transfer_pitch_deforming.csv")))}
    for name, mode, col in ENTRIES:
        plunge, pitch = dict(lin_plunge), dict(lin_pitch)
        target = plunge if mode == "plunge" else pitch
        for k in target:
            a1, a2 = target[k]
            p1, p2 = pulse[mode][k]
            target[k] = (p1, a2) if col == "A1j" else (a1, p2)
        p = os.path.join(out, f"linear_with_pulse_{name}.csv")
        write_plunge_pitch(p, plunge, pitch)
        runs.append((f"p-k, linear GAFs with the pulse's {name}", [p]))
    for label, files in runs:
        d = os.path.join(out, "".join(ch if ch.isalnum() else "_" for ch in label))
        j = flutter(exe, case, d, base + ["flutter.gaf_tables=" + ",".join(files)])
        results.append({"table": label, "qbar_flutter": j["qbar_flutter"],
                        "omega_flutter_over_omega_alpha": j["omega_flutter_over_omega_alpha"],
                        "g_method_qbar_flutter": j["classical"]["g"]["qbar_flutter"], "dir": d,
                        "points": j["classical"]["gaf_table"]["points"]})
    q0, w0 = results[0]["qbar_flutter"], results[0]["omega_flutter_over_omega_alpha"]
    for r in results:
        r["difference_qbar"] = r["qbar_flutter"] - q0 if r["qbar_flutter"] is not None else None
        r["difference_omega"] = (r["omega_flutter_over_omega_alpha"] - w0
                                 if r["omega_flutter_over_omega_alpha"] is not None else None)
    check = results[1]
    ok = (check["qbar_flutter"] is not None and abs(check["difference_qbar"]) <= 1e-4
          and abs(check["difference_omega"]) <= 1e-4)
    with open(os.path.join(out, "gaf_tables.csv"), "w") as f:
        w = csv.writer(f)
        w.writerow(["table", "qbar_flutter", "omega_flutter_over_omega_alpha", "difference_qbar", "difference_omega"])
        for r in results:
            w.writerow([r["table"], r["qbar_flutter"], r["omega_flutter_over_omega_alpha"], r["difference_qbar"],
                        r["difference_omega"]])
    with open(os.path.join(out, "gaf_tables.json"), "w") as f:
        json.dump({"results": [{k: v for k, v in r.items() if k != "dir"} for r in results], "check": {"linear_table_tolerance": 1e-4, "pass": ok}}, f, indent=1)

    # Mode 1's damping along the root locus: the eigenvalues, p-k on the linear table, p-k on the
    # pulse tables; the flutter points marked.
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5))
    shown = [results[0]] + [r for r in results if r["table"].startswith(("p-k, every 20th", "p-k, linear plunge",
                                                                        "p-k, pulse"))]
    colors = ["k", "C0", "C1", "C2", "C3"]
    for r, c in zip(shown, colors):
        with open(os.path.join(r["dir"], "flutter.json")) as f:
            m = json.load(f)["modes"][0]
        ax.plot(m["qbar"], m["sigma_over_omega_alpha"], "-" if c == "k" else "--", color=c, label=r["table"])
        bx.plot(m["qbar"], m["omega_over_omega_alpha"], "-" if c == "k" else "--", color=c, label=r["table"])
        if r["qbar_flutter"] is not None:
            ax.plot([r["qbar_flutter"]], [0.0], "o", color=c)
            ax.annotate(f"{r['qbar_flutter']:.3f}", (r["qbar_flutter"], 0.0), textcoords="offset points",
                        xytext=(4, 6 + 10 * colors.index(c)), color=c, fontsize=8)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("Qbar")
    ax.set_ylabel("mode 1: sigma / omega_alpha")
    ax.set_title("Isogai Case A, NACA 0012, M 0.8, 159x49: p-k on GAF tables")
    bx.set_xlabel("Qbar")
    bx.set_ylabel("mode 1: omega / omega_alpha")
    bx.set_title("frequency")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gaf_tables.png"), dpi=110)

    for r in results:
        q = r["qbar_flutter"]
        print(f"{r['table']:<58} Qbar_f {q if q is None else f'{q:.5f}'}"
              + ("" if r["difference_qbar"] is None else f" ({r['difference_qbar']:+.5f})")
              + f", w_f/w_a {r['omega_flutter_over_omega_alpha']}")
    if not ok:
        sys.exit(f"p-k on the linear table: Qbar_f {check['qbar_flutter']} against {q0} from the eigenvalues "
                 f"(tolerance 1e-4)")


if __name__ == "__main__":
    main()
