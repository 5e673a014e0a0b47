#!/usr/bin/env python3
"""Wind-off check of the wing's modal model (issue 14 item 4).

Usage: wind_off.py AEROMOL PROJECT_DIR OUT_DIR [--coarsening N]

With the air density taken to nearly nothing (wing.q_ratio = 1e-6) the aeroelastic transient of
models/agard445_6.toml is the structure's free vibration: every generalized coordinate, started
with its own initial velocity, must oscillate at its wind-off frequency sqrt(K_i/M_i) (9.545,
40.35, 50.22, 97.67 Hz). Each q_i is identified (one damped mode, eq. 9) and its frequency
compared with the structural one: the check fails above 0.1 %. Coarse mesh (default
coarsening 4): the flow hardly acts, so the mesh does not matter. Writes wind_off.csv.
"""
import json
import os
import subprocess
import sys

import numpy as np


def main():
    args = sys.argv[1:]
    coarsening = "4"
    if "--coarsening" in args:
        coarsening = args[args.index("--coarsening") + 1]
        args = [a for a in args if a not in ("--coarsening", coarsening)]
    aeromol, project, out = args[:3]
    os.makedirs(out, exist_ok=True)
    run = os.path.join(out, "run")
    cmd = [aeromol, "run", os.path.join(project, "models", "agard445_6.toml"), "--out", run,
           "--set", f"mesh.coarsening={coarsening}", "--set", "wing.q_ratio=1e-6",
           "--set", "aeroelastic.initial_velocity=1,1,1,1", "--set", "aeroelastic.duration=130",
           "--set", "aeroelastic.identify_modes=1", "--set", "aeroelastic.fit_start=0"]
    print(" ".join(cmd))
    subprocess.run(cmd, check=True)
    s = json.load(open(os.path.join(run, "summary.json")))
    w_alpha = 239.3
    failures = []
    rows = ["mode,structural_hz,identified_hz,relative_error,sigma_over_omega_alpha"]
    for m, mode in enumerate(s["wind_off_modes"], start=1):
        f_struct = mode["omega_rad_s"] / (2 * np.pi)
        fit = s["identification"][f"q{m}"]
        if "modes" not in fit:
            failures.append(f"q{m}: {fit.get('failure')}")
            continue
        md = fit["modes"][0]
        f_id = md["omega_over_omega_alpha"] * w_alpha / (2 * np.pi)
        err = f_id / f_struct - 1.0
        rows.append(f"{m},{f_struct:.6f},{f_id:.6f},{err:.3e},{md['sigma_over_omega_alpha']:.3e}")
        print(f"mode {m}: structural {f_struct:.4f} Hz, identified {f_id:.4f} Hz ({100 * err:+.4f} %), "
              f"sigma/omega_alpha {md['sigma_over_omega_alpha']:+.2e}")
        if abs(err) > 1e-3:
            failures.append(f"mode {m}: {100 * err:+.3f} % off")
    with open(os.path.join(out, "wind_off.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    for f in failures:
        print("FAIL:", f)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
