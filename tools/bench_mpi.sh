#!/usr/bin/env bash
# tools/bench_mpi.sh - the MPI scaling figures of docs/results.md, both sides in one run:
#   eval:  one process with one thread against NP ranks of one thread each on the same
#          batch (zemzev, default world, --optimal none); wall time of N episodes and of
#          2 episodes (the world build each process pays once), episodes/s of the batch
#          itself = (N - 2) / (wall_N - wall_2); the files must be identical.
#   train: configs/train_image_privileged.toml (update_shards = 2) for U updates, one
#          process against NP ranks, one thread each; medians over updates 2..U of
#          train.csv's steps_per_s, rollout_s and update_s.
# Prints one line per repetition and the medians.
#   tools/bench_mpi.sh [EPISODES=5000] [UPDATES=10] [REPS=3] [NP=2]
# MPIRUN (environment) is the launcher with its options, e.g. MPIRUN="srun" on Slurm or
# MPIRUN="mpirun --oversubscribe --allow-run-as-root" in a container as root.
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-5000} updates=${2:-10} reps=${3:-3} np=${4:-2}
pinpoint=${PINPOINT:-build/release/bin/pinpoint}
read -r -a mpirun <<<"${MPIRUN:-mpirun}"
out=${OUT:-out/bench_mpi}
rm -rf "$out" && mkdir -p "$out"

now() { date +%s.%N; }
wall() {  # wall seconds of a command, its output to $out/last.log
  local t0 t1
  t0=$(now)
  "$@" >"$out/last.log" 2>&1 || { cat "$out/last.log"; exit 1; }
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}'
}
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# Median of a train.csv column over updates 2..
column_median() { awk -F, -v c="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == c) k = i; next} NR > 2 {print $k}' "$1" | median; }

# What this machine gives two processes now: one CPU-bound loop alone, then two at once.
spin() { awk 'BEGIN {for (i = 0; i < 3e7; i++) s += i; print s}' >/dev/null; }
capacity() {
  local a b
  a=$(wall spin)
  b=$(wall bash -c "$(declare -f spin); spin & spin; wait")
  awk -v a="$a" -v b="$b" 'BEGIN {printf "machine: one loop %.2f s, two loops at once %.2f s: %.2f loops in the time of one (2.00 on two free cores)\n", a, b, 2 * a / b}'
}
capacity

ev=(eval --guidance zemzev --seed 1 --optimal none --threads 1)
echo "eval: $episodes episodes, 1 process x 1 thread against $np ranks x 1 thread; load: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$reps"); do
  s1=$(wall "$pinpoint" "${ev[@]}" --episodes 2 --out "$out/e1s")
  w1=$(wall "$pinpoint" "${ev[@]}" --episodes "$episodes" --out "$out/e1")
  sn=$(wall "${mpirun[@]}" -np "$np" "$pinpoint" "${ev[@]}" --episodes 2 --out "$out/ens")
  wn=$(wall "${mpirun[@]}" -np "$np" "$pinpoint" "${ev[@]}" --episodes "$episodes" --out "$out/en")
  cmp -s "$out/e1/episodes.csv" "$out/en/episodes.csv" && cmp -s "$out/e1/summary.json" "$out/en/summary.json" ||
    { echo "eval: the files of $np ranks differ from one process"; exit 1; }
  rate1=$(awk -v n="$episodes" -v w="$w1" -v s="$s1" 'BEGIN {print (n - 2) / (w - s)}')
  raten=$(awk -v n="$episodes" -v w="$wn" -v s="$sn" 'BEGIN {print (n - 2) / (w - s)}')
  printf 'eval rep %d: 1 proc %.1f s (setup %.1f s) %.1f ep/s | %d ranks %.1f s (setup %.1f s) %.1f ep/s | speed-up %.2f (wall %.2f) | files identical | load %s\n' \
    "$r" "$w1" "$s1" "$rate1" "$np" "$wn" "$sn" "$raten" "$(awk -v a="$raten" -v b="$rate1" 'BEGIN {print a / b}')" "$(awk -v a="$w1" -v b="$wn" 'BEGIN {print a / b}')" \
    "$(cut -d' ' -f1 /proc/loadavg)" | tee -a "$out/eval.txt"
done
for k in 11 21 25; do awk -v k=$k '{print $k}' "$out/eval.txt" | median; done | paste -sd' ' |
  awk -v np="$np" '{printf "eval medians: 1 proc %s ep/s, %d ranks %s ep/s, speed-up %s\n", $1, np, $2, $3}'

tr=(train --config configs/train_image_privileged.toml --seed 1 --threads 1 --updates "$updates")
echo "train: $updates updates of configs/train_image_privileged.toml, 1 process x 1 thread against $np ranks x 1 thread"
for r in $(seq "$reps"); do
  rm -rf "$out/t1" "$out/tn"
  "$pinpoint" "${tr[@]}" --out "$out/t1" >"$out/last.log" 2>&1 || { cat "$out/last.log"; exit 1; }
  "${mpirun[@]}" -np "$np" "$pinpoint" "${tr[@]}" --out "$out/tn" >"$out/last.log" 2>&1 || { cat "$out/last.log"; exit 1; }
  cut1=$(cut -d, -f1-$(($(head -1 "$out/t1/train.csv" | tr ',' '\n' | wc -l) - 6)) "$out/t1/train.csv" | md5sum)
  cutn=$(cut -d, -f1-$(($(head -1 "$out/tn/train.csv" | tr ',' '\n' | wc -l) - 6)) "$out/tn/train.csv" | md5sum)
  same=$([ "$cut1" = "$cutn" ] && echo "rows identical" || echo "ROWS DIFFER")
  line="train rep $r:"
  for c in steps_per_s rollout_s update_s; do
    line+=" $c $(column_median "$out/t1/train.csv" $c) / $(column_median "$out/tn/train.csv" $c)"
  done
  echo "$line | $same | load $(cut -d' ' -f1 /proc/loadavg)" | tee -a "$out/train.txt"
done
for k in 5 7 9 11 13 15; do awk -v k=$k '{print $k}' "$out/train.txt" | median; done | paste -sd' ' |
  awk -v np="$np" '{printf "train medians (1 proc / %d ranks): steps/s %s / %s (x%.2f), rollout_s %s / %s, update_s %s / %s\n", np, $1, $2, $2 / $1, $3, $4, $5, $6}'
capacity
