#!/usr/bin/env bash
# Tests: installs the dependencies, builds aeromol and runs the fast test suite (CTest label
# "fast"). Long verification runs: ctest --test-dir build -L verification.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build -L fast --output-on-failure -j 2
