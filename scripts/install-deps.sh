#!/usr/bin/env bash
# Installs everything the project needs from Debian's packages: the toolchain and the libraries.
# Quick when everything is already there (dpkg is asked first; apt-get runs only for what is missing).
set -euo pipefail

packages=(
  g++ cmake make pkg-config git
  libeigen3-dev libgsl-dev libgtest-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev
  liggghts openmpi-bin gnuplot-nox
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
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
