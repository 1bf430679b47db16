#!/usr/bin/env bash
# Training speed against threads: the same short image-mode training (configs/train_image.toml,
# U updates after one warm-up update, default 12) with 1 and with 2 threads, one after the
# other in this run; the 2-thread run also splits every minibatch in 2 update shards
# (results depend on the shard count, not on the thread count). Prints env steps per
# second of each (total env steps / total wall time over the updates after the first) and
# their ratio. Usage: tools/train_speed.sh [U]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
updates=${1:-12}
out=out/train_speed
mkdir -p $out
rate() {  # steps/s over updates 2..U of a train.csv
  python3 - "$1" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))[1:]
steps = sum(float(r["env_steps"]) for r in rows)
wall = sum(float(r["wall_s"]) for r in rows)
upd = sorted(float(r["update_s"]) for r in rows)
print(f"{steps / wall:.0f} {upd[len(upd) // 2]:.3f}")
PY
}
for t in 1 2; do
  cfg=$out/train_t$t.toml
  sed "s/^threads = .*/threads = $t\nupdate_shards = $t/" configs/train_image.toml > "$cfg"
  $pp train --config "$cfg" --out $out/t$t --overwrite --updates $((updates + 1)) --seed 1 > $out/t$t.log 2>&1
done
read -r r1 u1 < <(rate $out/t1/train.csv)
read -r r2 u2 < <(rate $out/t2/train.csv)
echo "threads 1: $r1 env steps/s (median PPO update ${u1} s)"
echo "threads 2: $r2 env steps/s (median PPO update ${u2} s, 2 update shards)"
python3 -c "print(f'ratio 2/1 threads: {$r2 / $r1:.2f}')"
