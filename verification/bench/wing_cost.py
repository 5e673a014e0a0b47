#!/usr/bin/env python3
"""Cost of the wing against the 2-D section, per cell and step (a benchmark, not a test).

Usage: wing_cost.py AEROMOL PROJECT_DIR OUT_DIR [--steps N]

One thread each (OMP_NUM_THREADS=1), sequentially, on an idle machine:
  1. steady AGARD 445.6 on the coarse 97x17x21 mesh, 10-order drop;
  2. N aeroelastic steps of the coarse wing (STM, dt 0.3, finite-difference stage products scaled
     per cell: the default and the model's);
  3. the same steps with exact complex-step products, for the ratio;
  4. the same steps with monolithic IMEX;
  5. N steps of Isogai Case A on 159x49 (STM, dt 0.1), the 2-D reference.
Prints a table of seconds, Newton and GMRES counts, and microseconds per cell and step.
"""
import json
import os
import subprocess
import sys


def run(aeromol, case, out, sets):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [aeromol, "run", case, "--out", out, "-q"] + [a for s in sets for a in ("--set", s)]
    subprocess.run(cmd, env=env, capture_output=True)
    return json.load(open(os.path.join(out, "summary.json")))


def main():
    args = [a for a in sys.argv[1:]]
    steps = 10
    if "--steps" in args:
        steps = int(args[args.index("--steps") + 1])
        args = args[:args.index("--steps")]
    aeromol, project, out = args[:3]
    os.makedirs(out, exist_ok=True)
    m = lambda name: os.path.join(project, "models", name)
    rows = []
    s = run(aeromol, m("agard445_6_steady.toml"), os.path.join(out, "steady"),
            ["mesh.coarsening=2", "steady.residual_drop=10"])
    cells = s["mesh"]["cells"]
    rows.append(("steady wing 97x17x21, 10 orders", cells, s["wall_seconds"], s["iterations"],
                 s["statistics"].get("linear_iterations", float("nan")), None))
    for label, extra in (("wing 97x17x21 STM dt 0.3, finite-difference products (default)", []),
                         ("wing 97x17x21 STM dt 0.3, complex-step products", ["time.jacobian_product=complex-step"]),
                         ("wing 97x17x21 monolithic IMEX dt 0.3", ["coupling.scheme=monolithic-imex"])):
        s = run(aeromol, m("agard445_6_coarse.toml"), os.path.join(out, "wing" + str(len(rows))),
                [f"aeroelastic.duration={0.3 * steps}"] + extra)
        st = s["statistics"]
        n = max(s["steps"], 1)
        rows.append((label + ("" if "failure" not in s else f" (failed at step {s['steps'] + 1})"), s["mesh"]["cells"],
                     s["march_wall_seconds"], st["nonlinear_iterations"] / n, st["linear_iterations"] / n, n))
    s = run(aeromol, m("isogai_case_a.toml"), os.path.join(out, "isogai"), [f"aeroelastic.duration={0.1 * steps}"])
    st = s["statistics"]
    n = max(s["steps"], 1)
    rows.append(("Isogai 159x49 STM dt 0.1", s["mesh"]["cells"], s["march_wall_seconds"],
                 st["nonlinear_iterations"] / n, st["linear_iterations"] / n, n))
    print("| run | cells | s | Newton (per step) | GMRES (per step) | steps | µs per cell (and step) |")
    print("|---|---|---|---|---|---|---|")
    for label, cells, sec, newton, gmres, n in rows:
        per = sec / cells * 1e6 / (n if n else 1)
        print(f"| {label} | {cells} | {sec:.2f} | {newton:.1f} | {gmres:.1f} | {n if n else ''} | {per:.1f} |")


if __name__ == "__main__":
    sys.exit(main())
