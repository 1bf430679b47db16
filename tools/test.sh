#!/usr/bin/env bash
# The whole test suite: installs what is missing (cross toolchains and emulators too),
# builds everything, and runs every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/deps.sh test
if [ ! -f build/release/CMakeCache.txt ]; then cmake --preset release >/dev/null; fi
cmake --build --preset release
ctest --preset release "$@"
