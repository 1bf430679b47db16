#!/usr/bin/env bash
# What the recurrence buys, on images (docs/results.md): the shipped recipe
# (configs/train_image_envelope.toml) against its feed-forward twin
# (configs/train_image_envelope_ff.toml: the GRU replaced by a 144 -> 73 tanh layer),
# two seeds per arm, each run 1800 updates on the machine's cores one after the other; then
# every run's best.bin over the 200 test episodes (seed 1, embedded defaults: the table of
# docs/results.md), the across-seed table per failure group and the learning curves.
#
# Usage: tools/ablation_image.sh [--retrain-shipped]
#   The GRU seed-1 arm is the recorded shipped run (docs/results/runs/image_envelope/);
#   --retrain-shipped trains it again too (same build: the same bits). Everything is
#   written under out/ablation/ (killed runs resume); about 30 min per run on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
retrain=0
if [ "${1:-}" = "--retrain-shipped" ]; then retrain=1; shift; fi
[ $# -eq 0 ] || { echo "ablation_image: unknown argument '$1' (usage: tools/ablation_image.sh [--retrain-shipped])" >&2; exit 2; }
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
out=out/ablation
mkdir -p $out

train() {  # name config seed
  if [ -f $out/$1/checkpoint.bin ]; then
    $pp train --resume --out $out/$1 --updates 1800
  else
    $pp train --config "$2" --seed "$3" --updates 1800 --out $out/$1
  fi
}
runs=(ff_s1 ff_s2 gru_s2)
train ff_s1 configs/train_image_envelope_ff.toml 1
train ff_s2 configs/train_image_envelope_ff.toml 2
train gru_s2 configs/train_image_envelope.toml 2
gru_s1=docs/results/runs/image_envelope
if [ $retrain = 1 ]; then train gru_s1 configs/train_image_envelope.toml 1; gru_s1=$out/gru_s1; fi

common=(--episodes 200 --seed 1)
[ -f $out/optimal/optimal.csv ] || $pp optimal "${common[@]}" --out $out/optimal
common+=(--optimal $out/optimal/optimal.csv)
$pp eval --guidance policy --weights $gru_s1/best.bin "${common[@]}" --out $out/eval-gru_s1
for r in "${runs[@]}"; do
  $pp eval --guidance policy --weights $out/$r/best.bin "${common[@]}" --out $out/eval-$r
done
py=/usr/bin/python3
$py tools/report/seeds.py --out $out/ablation.md \
  --arm "GRU=$out/eval-gru_s1,$out/eval-gru_s2" --arm "feed-forward=$out/eval-ff_s1,$out/eval-ff_s2"
$py tools/report/curves.py --out $out/curves --run "GRU s1=$gru_s1/eval.csv" --run "GRU s2=$out/gru_s2/eval.csv" \
  --run "feed-forward s1=$out/ff_s1/eval.csv" --run "feed-forward s2=$out/ff_s2/eval.csv"
