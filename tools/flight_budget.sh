#!/usr/bin/env bash
# Prints the flight module's budgets against the limits of docs/specification.md §11.1:
#   RAM (state + scratch) bytes, int16 weight bytes, instructions per step on aarch64,
#   PowerPC 750, SPARC (LEON3) and Cortex-M7 (float, fixed; one table), and the Cortex-M7 image's
#   arm-none-eabi-size .text/.data/.bss.
# Usage: tools/flight_budget.sh [build-dir]   (default build/release; the host build
#   builds the cross images under <build-dir>/flight-aarch64 and flight-cortex-m7)
# Instructions are counted by qemu-aarch64 -singlestep -d exec,nochain (one log line per
# executed guest instruction; Debian's qemu-user ships no TCG plugins): per step =
# (count(N steps) - count(0 steps)) / N, on the committed weights, clean inputs. The
# Cortex-M7 image runs on qemu-system-arm -machine mps2-an500 with the same flags (system
# mode, log to a file); its arguments come by semihosting (SYS_GET_CMDLINE, startup.cpp).
# The budget (400 000) is the spec's for aarch64; the other targets are reported beside it.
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
mbytes=$(qemu-aarch64 "$a64" sizes | awk '/trn_map_bytes/ {print $2}')
f32b=$(qemu-aarch64 "$a64" sizes | awk '/f32_blob_bytes/ {print $2}')
echo "  RAM budget 65536 B (network, monitor and map matcher): f32 $ram_f32, q15 $ram_q15; int16 weight budget 131072 B: $wbytes"
echo "  weights + map budget 524288 B: float blob $f32b + map $mbytes = $((f32b + mbytes))"

count() {  # qemu image mode steps -> executed instructions
  "$1" -singlestep -d exec,nochain "$2" count "$3" "$4" 2>&1 >/dev/null | grep -c '^Trace'
}
m7_qemu=(qemu-system-arm -machine mps2-an500 -cpu cortex-m7 -nographic -monitor none -serial none)
count_m7() {  # ignored image mode steps -> executed instructions (qemu-system-arm)
  local log n
  log=$(mktemp)
  "${m7_qemu[@]}" -singlestep -d exec,nochain -D "$log" -kernel "$2" \
    -semihosting-config "enable=on,target=native,arg=flight_hash,arg=count,arg=$3,arg=$4" >/dev/null 2>&1
  n=$(grep -c '^Trace' "$log")
  rm -f "$log"
  echo "$n"
}
rows=()
per_step() {  # label counter runner image -> one table row
  local row="$1" per c0 cn
  for mode in f32 q15 f32mon q15mon trn; do
    # With the monitor (count mode latches it at step 3): from step 5, the fallback flying
    # beside the network, the most a step costs.
    base=0
    [[ $mode == *mon ]] && base=5
    c0=$($2 "$3" "$4" $mode $base)
    cn=$($2 "$3" "$4" $mode $((base + steps)))
    per=$(( (cn - c0) / steps ))
    row="$row|$per"
  done
  rows+=("$row")
}
per_step aarch64 count qemu-aarch64 "$a64"
# Big-endian PowerPC (-mcpu=750), when its cross build exists.
ppc=$build/flight-powerpc/flight/flight_hash
if [ -e "$ppc" ]; then per_step "powerpc 750" count qemu-ppc "$ppc"; fi
# Big-endian SPARC V8 (-mcpu=leon3), when its cross build exists.
sparc=$build/flight-sparc/flight/flight_hash
if [ -e "$sparc" ]; then per_step "sparc leon3" count qemu-sparc32plus "$sparc"; fi
# An image built before startup.cpp read its command line runs the whole sequence.
m7_sizes=$("${m7_qemu[@]}" -kernel "$m7" -semihosting-config enable=on,target=native,arg=flight_hash,arg=sizes 2>&1)
if [[ $m7_sizes == *ram_bytes* ]]; then
  per_step "cortex-m7" count_m7 - "$m7"
else
  rows+=("cortex-m7|(image without semihosting arguments: rebuild)|")
fi
echo "== instructions per step (qemu -singlestep, $steps steps; aarch64 budget 400000 without the monitor (spec §11.1), 1500000 with it (network + navigator + monitor + fallback + the map matcher at its costliest))"
echo "   (trn: one call of the map matcher at its costliest, a 32-pixel template over +-4 pixels, refined; +trn: the monitored step plus it)"
printf '  %-12s %12s %12s %12s %12s %10s %12s %12s  %s\n' target f32 q15 f32+monitor q15+monitor trn f32+mon+trn q15+mon+trn "aarch64 budget"
for r in "${rows[@]}"; do
  IFS='|' read -r t f q fm qm tr <<<"$r"
  verdict=""
  ft="" qt=""
  if [[ $tr =~ ^[0-9]+$ ]]; then ft=$((fm + tr)); qt=$((qm + tr)); fi
  if [ "$t" = aarch64 ]; then
    verdict=ok
    { [ "$f" -le 400000 ] && [ "$q" -le 400000 ] && [ "$ft" -le 1500000 ] && [ "$qt" -le 1500000 ]; } || verdict=OVER
  fi
  printf '  %-12s %12s %12s %12s %12s %10s %12s %12s  %s\n' "$t" "$f" "$q" "$fm" "$qm" "$tr" "$ft" "$qt" "$verdict"
done

echo "== cortex-m7 image (arm-none-eabi-size; .text includes .rodata = both weight sets)"
arm-none-eabi-size "$m7" | sed 's/^/  /'
arm-none-eabi-size -A "$m7" | awk '$1 ~ /^\.(text|data|bss|isr_vector|init_array)$/ {printf "  %-12s %8d\n", $1, $2}'
