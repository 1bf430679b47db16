#!/usr/bin/env bash
# tools/stack_usage.sh - worst-case stack depth of the flight module's entry points
# (init, reset, step per arithmetic; the rig link's decoder_push/encode_frame) on the
# two flight targets, aarch64 Linux and bare-metal Cortex-M7, from GCC's own frame sizes.
#
# Why: the stack is scratch memory of the guidance call. Spec §11.1 caps state + scratch
# of one guidance instance with its monitor and map matcher at 64 KiB; the largest
# instance (FlightGuidance<ArithF32>, `flight_hash sizes`: ram_bytes_f32 = 34992 B)
# leaves 65536 - 34992 = 30544 B, which is the stack budget: every single frame
# (-Werror=stack-usage=30544, the build fails) and the deepest chain of every entry point
# (tools/stack_usage.py) must fit it.
#
# Builds flight only, with the options of the cross sub-builds of flight/CMakeLists.txt
# (PINPOINT_FLIGHT_ONLY=ON, Release, the toolchain file) plus -fstack-usage
# -fcallgraph-info=su, in <root>/stack-aarch64 and <root>/stack-cortex-m7, then walks the
# .ci call graphs of the flight libraries (tools/stack_usage.py: fails on recursion,
# dynamic frames, unresolved indirect calls). Writes <root>/stack-usage.csv.
# Usage: tools/stack_usage.sh [root]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
root=${1:-build}
ram_budget=65536
largest_instance=34992   # ram_bytes_f32 of `flight_hash sizes` (checked below)
budget=$((ram_budget - largest_instance))
flags="-fstack-usage -fcallgraph-info=su -Werror=stack-usage=$budget"
csv=$root/stack-usage.csv
append=""

build_target() {  # name toolchain -> builds <root>/stack-<name>
  local dir=$root/stack-$1
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    # CXXFLAGS is prepended to the toolchain's CMAKE_CXX_FLAGS_INIT (Cortex-M7 flags kept).
    CXXFLAGS="$flags" nice -n 10 cmake -S . -B "$dir" -G Ninja -DPINPOINT_FLIGHT_ONLY=ON \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchains/$2.cmake" >/dev/null
  fi
  nice -n 10 cmake --build "$dir" --target pinpoint_flight pinpoint_flight_link flight_hash -j2 >/dev/null
}

build_target aarch64 aarch64-linux-gnu
build_target cortex-m7 cortex-m7
# The instance size the budget is derived from, measured on the aarch64 image.
measured=$(qemu-aarch64 "$root/stack-aarch64/flight/flight_hash" sizes | awk '/ram_bytes_f32/ {print $2}')
if [ "$measured" != "$largest_instance" ]; then
  echo "stack_usage: ram_bytes_f32 is $measured, not $largest_instance: update largest_instance" >&2
  exit 1
fi
echo "stack budget: $ram_budget B (spec §11.1 RAM, with the monitor) - $largest_instance B (GuidanceF32) = $budget B"
status=0
for t in aarch64 cortex-m7; do
  ci=$(ls "$root/stack-$t"/flight/CMakeFiles/pinpoint_flight.dir/src/*.ci \
          "$root/stack-$t"/flight/CMakeFiles/pinpoint_flight_link.dir/src/*.ci)
  # shellcheck disable=SC2086  # the .ci list is word-split on purpose
  python3 tools/stack_usage.py --target "$t" --budget "$budget" --csv "$csv" $append $ci || status=1
  append=--append
done
echo "wrote $csv"
exit $status
