#!/usr/bin/env bash
# First README command: install the dependencies (Debian packages), build (Release), and run the
# main job on the small default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/vem run studies/scenes/small.json -o runs/small --force
