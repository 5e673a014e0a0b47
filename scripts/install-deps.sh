#!/usr/bin/env bash
# Installs aeromol's build and run dependencies from Debian 12 packages. Idempotent: packages
# already present are not touched, and apt-get runs only when something is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libsundials-dev libsuitesparse-dev libeigen3-dev libboost-test-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libfftw3-dev
  python3 python3-numpy python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
