#!/usr/bin/env python3
"""Verification (a): steady NACA 0012, M 0.8, alpha 0 on the 159x49 C-mesh (paper Fig. 3).

usage: check.py AEROMOL_BIN SOURCE_DIR OUT_DIR
Runs the demo case, plots the upper-surface Cp (OUT_DIR/cp.png) and checks:
  - the residual dropped at least 10 orders,
  - CL = 0 by symmetry to round-off (|CL| < 1e-10),
  - the upper-surface shock stands near mid-chord (0.45 < x_s/c < 0.55), as in the paper's Fig. 3.
Exit status 0 when all hold."""
import json, os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
import plot_cp  # noqa: E402


def main():
    exe, src, out = sys.argv[1:4]
    subprocess.run([exe, "run", os.path.join(src, "models", "naca0012_steady.toml"), "--out", out, "-q"], check=True)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    x, y, cp, _ = plot_cp.load(out)
    upper = sorted((xi, ci) for xi, yi, ci in zip(x, y, cp) if yi >= 0)
    xs = plot_cp.shock_position([p[0] for p in upper], [p[1] for p in upper])
    sys.argv = ["plot_cp.py", out]
    plot_cp.main()
    failures = []
    if s["residual_drop_orders"] < 10.0:
        failures.append(f"residual dropped only {s['residual_drop_orders']:.2f} orders")
    if abs(s["cl"]) > 1e-10:
        failures.append(f"|CL| = {abs(s['cl']):.3e} is not round-off")
    if not 0.45 < xs < 0.55:
        failures.append(f"shock at x/c = {xs:.3f}, expected near mid-chord")
    print(f"drop {s['residual_drop_orders']:.2f} orders in {s['iterations']} iterations, {s['wall_seconds']:.2f} s; "
          f"CL {s['cl']:.2e}, CD {s['cd']:.6f}, CM {s['cm']:.2e}; shock at x/c = {xs:.3f}")
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
