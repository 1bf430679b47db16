#!/usr/bin/env bash
# The main job on the embedded defaults: installs what is missing, builds, and flies a
# Monte Carlo batch of 100 landings with all dispersions; results in out/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/deps.sh build
if [ ! -f build/release/CMakeCache.txt ]; then cmake --preset release >/dev/null; fi
cmake --build --preset release --target pinpoint
build/release/bin/pinpoint eval --guidance zemzev --episodes 100 --seed 1 --out out/main "$@"
