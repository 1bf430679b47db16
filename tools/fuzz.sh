#!/usr/bin/env bash
# tools/fuzz.sh - the long fuzz runs of tests/fuzz/ (the ctests fuzz_<name> are the short
# ones, 10^4 executions each).
#
# Why: the link decoder and the weight-blob check are flight code that must survive any
# input; the ground loaders (checkpoint, TOML configuration, scenario CSV) read files a
# person edits. Flight targets are built here with clang++-14 and libFuzzer
# (-fsanitize=fuzzer,address,undefined: coverage-guided, every ASan/UBSan report fatal) in
# build/fuzz, from flight/ sources only. The ground targets link the whole host library
# stack (Eigen, toml++, the trainer), built with g++ in build/release: they run with the
# plain seeded mutation driver (tests/fuzz/driver.cpp), built by this script's cmake call.
#
# Usage: tools/fuzz.sh [runs] [ground-runs]   (default 1000000 each; build/release must be
#   configured). Prints executions, time, exec/s and findings per target; exits 1 on a
#   finding (inputs under build/fuzz/findings/).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
ground_runs=${2:-$runs}
# The weight-blob target hashes a 105-209 KB blob and may fly two steps per execution
# (about 370 exec/s under ASan/UBSan here): WEIGHT_BLOB_RUNS sets its count apart.
declare -A target_runs=([link]=$runs [weight_blob]=${WEIGHT_BLOB_RUNS:-$runs})
out=build/fuzz
mkdir -p "$out/findings"
cxx=${CXX_FUZZ:-clang++-14}
# shellcheck disable=SC2054  # the commas belong to -fsanitize=fuzzer,address,undefined
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -ffp-contract=off
       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -Iflight/include -Iflight -Itests/fuzz)
declare -A sources=([link]="flight/src/link.cpp" [weight_blob]="flight/src/executive.cpp")
declare -A max_len=([link]=4096 [weight_blob]=1024 [checkpoint]=8192 [config]=8192 [scenario]=4096)
results=()
status=0

libfuzzer_run() {  # name -> one result line
  local name=$1 bin=$out/fuzz_$1 work=$out/corpus/$1 log=$out/$1.log
  nice -n 10 "$cxx" "${flags[@]}" "tests/fuzz/fuzz_$name.cpp" "${sources[$name]}" -o "$bin"
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/"$name"/* "$work"/
  local rc=0 t0 t1
  t0=$(date +%s.%N)
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 nice -n 10 "$bin" -runs="${target_runs[$name]}" -seed=1 \
    -max_len="${max_len[$name]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$out/findings/$name-" "$work" >"$log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  local execs secs
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  secs=$(echo "$t1 - $t0" | bc)
  results+=("$(printf '%-12s libFuzzer+ASan+UBSan %10s executions in %8.1f s (%6.0f exec/s, build excluded), findings %s' \
    "$name" "${execs:-0}" "$secs" "$(echo "${execs:-0} / $secs" | bc)" "$([ $rc -eq 0 ] && echo 0 || echo "1 (see $log)")")")
  [ $rc -eq 0 ] || status=1
}

driver_run() {  # name -> one result line (plain driver, g++ build)
  local name=$1 bin=build/release/tests/fuzz/fuzz_$1 log=$out/$1.log rc=0
  mkdir -p "$out/findings/$name"
  nice -n 10 "$bin" --runs "$ground_runs" --seed 1 --corpus "tests/fuzz/corpus/$name" \
    --max-len "${max_len[$name]}" --crash-dir "$out/findings/$name" >"$log" 2>&1 || rc=$?
  local line
  line=$(grep '^fuzz done' "$log" || echo "no result: finding, see $log")
  results+=("$(printf '%-12s g++ driver           %s' "$name" "${line#fuzz done: }")")
  [ $rc -eq 0 ] || status=1
}

nice -n 10 cmake --build build/release --target fuzz_checkpoint fuzz_config fuzz_scenario -j2 >/dev/null
for t in link weight_blob; do libfuzzer_run "$t"; done
for t in checkpoint config scenario; do driver_run "$t"; done
echo "== fuzz: runs link ${target_runs[link]}, weight_blob ${target_runs[weight_blob]} (libFuzzer); $ground_runs per ground target (driver)"
printf '  %s\n' "${results[@]}"
exit $status
