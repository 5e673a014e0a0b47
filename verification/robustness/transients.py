#!/usr/bin/env python3
"""Issue 13 item 10: the Isogai Case A transient (models/isogai_case_a.toml, 159x49, Q̄ 0.5,
initial velocity [2, 2], 100 c/a_inf) with each combination of coupling scheme, time integrator,
flux, limiter and far-field distance that the case schema allows, one run per core.

Usage: transients.py AEROMOL ROOT OUT [--set corners|product] [--jobs N] [--only NAME ...]

A run passes if it reaches its last step (exit 0); the combinations that aeromol refuses up front
(exit 1) are listed with the reason. Writes OUT/transients.csv and OUT/transients.md (the table
in docs/reliability.md). This is a long run (about 4-5 minutes per case on one core), not a test.
"""
import argparse
import concurrent.futures as cf
import csv
import itertools
import json
import os
import subprocess
import sys
import time

SCHEMES = {  # name: --set values
    "stm": ["coupling.scheme=stm"],
    "staggered": ["coupling.scheme=staggered"],
    "subiterated": ["coupling.scheme=subiterated"],
    "monolithic-imex": ["coupling.scheme=monolithic-imex"],
    "monolithic-implicit": ["coupling.scheme=monolithic-implicit"],
    "stm-cvode": ["coupling.scheme=stm", "time.integrator=cvode-bdf"],
    "staggered-cvode": ["coupling.scheme=staggered", "time.integrator=cvode-bdf"],
    "monolithic-bdf": ["coupling.scheme=monolithic-implicit", "time.integrator=cvode-bdf"],
}
FLUXES = ["van-leer", "roe"]
LIMITERS = ["van-albada", "none"]
CHORDS = [15, 100]

# The runs not in docs/reliability.md's first table (2026-12-17): the unlimited scheme, CVODE in
# the partitioned schemes, and one refusal of each kind.
CORNERS = [
    ("stm", "roe", "none", 100), ("monolithic-imex", "van-leer", "none", 100),
    ("monolithic-imex", "roe", "none", 15), ("staggered", "van-leer", "none", 15),
    ("stm-cvode", "roe", "van-albada", 100), ("staggered-cvode", "van-leer", "van-albada", 100),
    ("stm-cvode", "van-leer", "van-albada", 15), ("monolithic-bdf", "roe", "none", 100),
    ("stm", "van-leer", "minmod", 15),
]


def name_of(c):
    return "_".join(str(x) for x in c)


def run(aeromol, root, out, combo):
    scheme, flux, limiter, chords = combo
    d = os.path.join(out, name_of(combo))
    sets = SCHEMES[scheme] + [f"scheme.flux={flux}", f"scheme.limiter={limiter}",
                              f"mesh.far_field_chords={chords}", "aeroelastic.initial_velocity=2,2"]
    cmd = [aeromol, "run", os.path.join(root, "models/isogai_case_a.toml"), "--quiet", "--out", d]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    row = {"run": name_of(combo), "exit": p.returncode, "wall_s": round(time.time() - t0, 1),
           "message": (p.stderr.strip().splitlines() or p.stdout.strip().splitlines() or [""])[-1]}
    try:
        s = json.load(open(os.path.join(d, "summary.json")))
        st = s["statistics"]
        q2 = s["identification"]["q2"]["modes"]
        steps = s["steps"]  # statistics.flow_steps counts only the partitioned schemes' flow steps
        row.update(steps=steps, halved=st.get("halved_steps", 0),
                   newton_per_step=round(st["nonlinear_iterations"] / max(steps, 1), 2),
                   gmres_per_step=round(st["linear_iterations"] / max(steps, 1), 1),
                   sigma1=round(q2[0]["sigma_over_omega_alpha"], 5), omega1=round(q2[0]["omega_over_omega_alpha"], 5),
                   sigma2=round(q2[1]["sigma_over_omega_alpha"], 5))
    except (OSError, KeyError, IndexError, ValueError):
        pass
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aeromol")
    ap.add_argument("root")
    ap.add_argument("out")
    ap.add_argument("--set", dest="which", choices=["corners", "product"], default="corners")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="*", default=None, help="run names (scheme_flux_limiter_chords)")
    a = ap.parse_args()
    combos = CORNERS if a.which == "corners" else list(itertools.product(SCHEMES, FLUXES, LIMITERS, CHORDS))
    if a.only:
        combos = [c for c in combos if name_of(c) in a.only]
    os.makedirs(a.out, exist_ok=True)
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        rows = list(ex.map(lambda c: run(os.path.abspath(a.aeromol), a.root, a.out, c), combos))
    keys = ["run", "exit", "steps", "halved", "newton_per_step", "gmres_per_step", "sigma1", "omega1", "sigma2",
            "wall_s", "message"]
    with open(os.path.join(a.out, "transients.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "transients.md"), "w") as f:
        f.write("| run | exit | steps | halved | Newton/step | GMRES/step | σ₁/ω_α | ω₁/ω_α | σ₂/ω_α |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            if r["exit"] == 0:
                f.write("| {run} | 0 | {steps} | {halved} | {newton_per_step} | {gmres_per_step} | {sigma1:+.5f} | "
                        "{omega1:.5f} | {sigma2:+.5f} |\n".format(**r))
            else:
                f.write(f"| {r['run']} | {r['exit']} | {r['message'][:160]} | | | | | | |\n")
    failed = [r["run"] for r in rows if r["exit"] not in (0, 1)]
    print(open(os.path.join(a.out, "transients.md")).read())
    if failed:
        print("did not reach the end:", ", ".join(failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
