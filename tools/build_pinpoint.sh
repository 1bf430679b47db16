#!/usr/bin/env bash
# Installs what is missing for a build, configures once and builds the pinpoint command
# (the shared first step of tools/main.sh and tools/results.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/deps.sh build
if [ ! -f build/release/CMakeCache.txt ]; then cmake --preset release >/dev/null; fi
cmake --build --preset release --target pinpoint
