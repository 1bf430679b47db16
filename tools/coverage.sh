#!/usr/bin/env bash
# Statement (line) and branch coverage of flight/ by its host tests: configures the
# instrumented flight-only build (preset `coverage`: --coverage -O0, build/coverage),
# builds it, runs its ctest on fresh counters and reports through tools/coverage.py
# (gcov --json-format; table per file, totals, uncovered file:line, coverage.csv).
# MC/DC is not measured: gcc 12 has no condition coverage, clang-14 no -fcoverage-mcdc.
# Exit status 1 when below the targets (lines 98 %, branches 95 %).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/coverage
if [ ! -f "$build/CMakeCache.txt" ]; then nice -n 10 cmake --preset coverage >/dev/null; fi
# Counters from scratch: stale ones before the build (its test discovery runs the
# programs), and the discovery's own after it.
find "$build" -name '*.gcda' -delete
nice -n 10 cmake --build "$build" -j2
find "$build" -name '*.gcda' -delete
nice -n 10 ctest --test-dir "$build" -j2 --output-on-failure --no-tests=error
python3 tools/coverage.py "$build" .
