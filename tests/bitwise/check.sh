#!/usr/bin/env bash
# The refactor guard: runs the reference cases with AEROMOL into OUT and compares them with
# tests/bitwise/reference bit for bit (tests/bitwise/README.md).
#   bash tests/bitwise/check.sh AEROMOL OUT
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$2"
bash "$here/run_cases.sh" "$1" "$2" 2
python3 "$here/compare.py" "$here/reference" "$2"
# Results must not depend on the thread count: the 2-thread runs equal the 1-thread ones.
for f in stm/history.csv steady/surface.csv steady/flow.vts restart/history.csv; do
  cmp "$2/$f" "$2/${f/\//_threads/}" || { echo "differs with 2 threads: $f"; exit 1; }
done
