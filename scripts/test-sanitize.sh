#!/usr/bin/env bash
# The fast tests under AddressSanitizer + UBSan (-DAEROMOL_SANITIZE=ON) in ./build-sanitize: about
# 16 min to build and 3 min to run on 2 cores. The bit-for-bit guard (Release reference outputs)
# and the end-to-end CLI test (timed signals) are left to the Release run of scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Release -DAEROMOL_SANITIZE=ON > build-sanitize.log || {
  cat build-sanitize.log; exit 1; }
cmake --build build-sanitize -j "$(nproc)"
ctest --test-dir build-sanitize -L fast -E "^(bitwise|cli)$" --output-on-failure -j 2 --timeout 900
