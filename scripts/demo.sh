#!/usr/bin/env bash
# Demo: installs the dependencies, builds aeromol (Release) and runs the steady NACA 0012 case
# (M 0.8, alpha 0, 159x49), writing results/naca0012_steady/ and its Cp plot cp.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/aeromol run models/naca0012_steady.toml --out results/naca0012_steady
/usr/bin/python3 verification/steady_naca0012/plot_cp.py results/naca0012_steady
