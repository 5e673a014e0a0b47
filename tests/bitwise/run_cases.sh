#!/usr/bin/env bash
# Runs the bit-for-bit reference cases of the refactor guard (tests/bitwise/README.md) with the
# given aeromol binary into OUT: a steady solve, short Isogai transients for every coupling scheme
# and solver option on 81x25 (with a checkpoint restart), and pulse and harmonic GAF runs on 41x13.
#   bash tests/bitwise/run_cases.sh AEROMOL OUT [JOBS]
set -euo pipefail
aeromol=$(realpath "$1"); out=$2; jobs=${3:-2}
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"; out=$(realpath "$out")
cd "$root"
S81="--set mesh.ni=81 --set mesh.nj=25"
S41="--set mesh.ni=41 --set mesh.nj=13"
A="models/isogai_case_a.toml $S81 --set aeroelastic.duration=1.5 --set aeroelastic.checkpoint_every=5"
cases=(
  "steady|models/naca0012_steady.toml $S81"
  "stm|$A"
  "stm_threads|$A --set analysis.threads=2"
  "steady_threads|models/naca0012_steady.toml $S81 --set analysis.threads=2"
  "staggered|$A --set coupling.scheme=staggered"
  "subiterated_iqn|$A --set coupling.scheme=subiterated"
  "subiterated_aitken|$A --set coupling.scheme=subiterated --set coupling.acceleration=aitken"
  "subiterated_none|$A --set coupling.scheme=subiterated --set coupling.acceleration=none"
  "monolithic_imex|$A --set coupling.scheme=monolithic-imex"
  "monolithic_implicit|$A --set coupling.scheme=monolithic-implicit"
  "monolithic_cvode|$A --set coupling.scheme=monolithic-implicit --set time.integrator=cvode-bdf"
  "monolithic_klu|$A --set coupling.scheme=monolithic-implicit --set time.linear_solver=klu --set time.adaptive=true --set aeroelastic.duration=0.3"
  "monolithic_coupled_klu|$A --set coupling.scheme=monolithic-imex --set time.preconditioner=coupled-klu"
  "stm_options|$A --set aeroelastic.mesh_motion=static-modes --set coupling.mesh_trajectory=hermite --set coupling.load_wall_velocity=structure --set time.preconditioner=klu"
  "stm_cvode|$A --set time.integrator=cvode-bdf --set output.snapshot_every=5"
  "stm_excitation|$A --set aeroelastic.initial_velocity=0,0 --set aeroelastic.excitation_amplitude=0.01,0.001"
  "pulse|models/naca0012_pulse.toml $S41 --set time.pulse_duration=6 --set time.rtol=1e-6 --set time.atol=1e-9"
  "harmonic|models/naca0012_harmonic.toml $S41 --set motion.reduced_frequencies=0,0.5 --set time.max_cycles=2 --set time.steps_per_cycle=16"
)
run_one() {
  local name=${1%%|*} args=${1#*|}
  # shellcheck disable=SC2086
  "$aeromol" run $args --out "$out/$name" -q > "$out/$name.log" 2>&1 || echo "exit $?" >> "$out/$name.log"
}
export -f run_one; export aeromol out
printf '%s\n' "${cases[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {}
# A restart: 10 steps, then continue to 15 from the checkpoint (must equal the 15-step run).
"$aeromol" run $A --set aeroelastic.duration=1.0 --out "$out/restart" -q > "$out/restart.log" 2>&1
"$aeromol" run $A --restart "$out/restart" --out "$out/restart" -q >> "$out/restart.log" 2>&1 || echo "exit $?" >> "$out/restart.log"
# The same restart continued on 2 threads (analysis.threads does not bind a checkpoint).
"$aeromol" run $A --set aeroelastic.duration=1.0 --out "$out/restart_threads" -q > "$out/restart_threads.log" 2>&1
"$aeromol" run $A --restart "$out/restart_threads" --out "$out/restart_threads" --set analysis.threads=2 -q \
  >> "$out/restart_threads.log" 2>&1 || echo "exit $?" >> "$out/restart_threads.log"
rm -f "$out"/*/checkpoint.bin "$out"/*/state.bin
