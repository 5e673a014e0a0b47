#!/usr/bin/env bash
# Demo: installs the dependencies, builds aeromol (Release) and runs the Isogai Case A flutter
# sweep (NACA 0012, M 0.8, the paper's STM predictor-corrector) at Qbar = 0.3 ... 0.6 on the
# coarser 81x25 C-mesh (4 transients of 100 c/a_inf, both cores, ~4 min; the 159x49 mesh of the
# paper takes ~10 min per transient, see docs/performance.md). Writes results/isogai_sweep_81x25/:
# sweep.csv, sweep.json (damping and frequency per Qbar, flutter Qbar) and the plot sweep.svg.
# Then the linear flutter analysis of the same case (eigenvalues of the coupled Jacobian, ~20 s):
# results/isogai_flutter_81x25/flutter.json and root_locus.svg. The two differ on this mesh: the
# transients start at the paper's amplitude, where the shocks' response is not linear
# (docs/linear-flutter.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/aeromol sweep models/isogai_case_a.toml --qbar 0.3:0.6:0.1 --set mesh.ni=81 --set mesh.nj=25 \
  --out results/isogai_sweep_81x25
./build/aeromol flutter models/isogai_case_a.toml -q --set mesh.ni=81 --set mesh.nj=25 \
  --out results/isogai_flutter_81x25
