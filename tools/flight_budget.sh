#!/usr/bin/env bash
# Prints the flight module's budgets against the limits of docs/specification.md §11.1:
#   RAM (state + scratch) bytes, int16 weight bytes, instructions per step on aarch64
#   and PowerPC 750 (float, fixed), and the Cortex-M7 image's arm-none-eabi-size
#   .text/.data/.bss.
# Usage: tools/flight_budget.sh [build-dir]   (default build/release; the host build
#   builds the cross images under <build-dir>/flight-aarch64 and flight-cortex-m7)
# Instructions are counted by qemu-aarch64 -singlestep -d exec,nochain (one log line per
# executed guest instruction; Debian's qemu-user ships no TCG plugins): per step =
# (count(N steps) - count(0 steps)) / N, on the committed weights, clean inputs.
set -euo pipefail
build=${1:-build/release}
host=$build/flight/flight_hash
a64=$build/flight-aarch64/flight/flight_hash
m7=$build/flight-cortex-m7/flight/flight_hash.elf
steps=${FLIGHT_BUDGET_STEPS:-3}
for f in "$host" "$a64" "$m7"; do
  [ -e "$f" ] || { echo "flight_budget: missing $f (build $build first)" >&2; exit 1; }
done

echo "== sizes (aarch64 build)"
qemu-aarch64 "$a64" sizes | sed 's/^/  /'
ram_f32=$(qemu-aarch64 "$a64" sizes | awk '/ram_bytes_f32/ {print $2}')
ram_q15=$(qemu-aarch64 "$a64" sizes | awk '/ram_bytes_q15/ {print $2}')
wbytes=$(qemu-aarch64 "$a64" sizes | awk '/int16_weight_bytes/ {print $2}')
echo "  RAM budget 32768 B: f32 $ram_f32, q15 $ram_q15; int16 weight budget 131072 B: $wbytes"

count() {  # qemu image mode steps -> executed instructions
  "$1" -singlestep -d exec,nochain "$2" count "$3" "$4" 2>&1 >/dev/null | grep -c '^Trace'
}
per_step() {  # target qemu image
  echo "== instructions per step ($1, qemu -singlestep, $steps steps)"
  for mode in f32 q15; do
    c0=$(count "$2" "$3" $mode 0)
    cn=$(count "$2" "$3" $mode "$steps")
    per=$(( (cn - c0) / steps ))
    verdict=ok; [ "$per" -le 400000 ] || verdict=OVER
    echo "  $mode: $per instructions/step (budget 400000: $verdict)"
  done
}
per_step aarch64 qemu-aarch64 "$a64"
# Big-endian PowerPC (-mcpu=750), when its cross build exists.
ppc=$build/flight-powerpc/flight/flight_hash
if [ -e "$ppc" ]; then per_step "powerpc 750" qemu-ppc "$ppc"; fi

echo "== cortex-m7 image (arm-none-eabi-size; .text includes .rodata = both weight sets)"
arm-none-eabi-size "$m7" | sed 's/^/  /'
arm-none-eabi-size -A "$m7" | awk '$1 ~ /^\.(text|data|bss|isr_vector|init_array)$/ {printf "  %-12s %8d\n", $1, $2}'
