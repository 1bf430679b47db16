#!/usr/bin/env bash
# Reproduces the shipped image policy end to end: the privileged training run of
# configs/train_image_envelope.toml (DAgger from a ZEM/ZEV teacher on the true state with
# the auxiliary state head and the asymmetric critic, across the operating envelope, the
# frames standardised by the flight module; one `pinpoint train`), its export to a flight
# weight header and the auxiliary head's error profile. Prints and records the wall time.
#
# Usage: tools/train_shipped.sh [--install] [UPDATES]   (default 1800 updates)
#   Everything is written under out/train/image_envelope/ (a killed run resumes); the
#   recorded run docs/results/runs/image_envelope/ and the shipped header
#   flight/generated/ppo_image_envelope_seed1.hpp are replaced only with --install.
# Reproducibility: the same build (compiler, instruction set: run.json and the header's
# measured-errors line name it), configuration, seed and update count give the same bits
# for any thread count; another build or instruction set gives the same run only
# statistically (docs/results.md gives the measured spread).
set -euo pipefail
cd "$(dirname "$0")/.."
install=0
if [ "${1:-}" = "--install" ]; then install=1; shift; fi
updates=${1:-1800}
case "$updates" in ''|*[!0-9]*) echo "train_shipped: UPDATES must be a positive integer, got '$updates'" >&2; exit 2;; esac
t0=$(date +%s)
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
run=out/train/image_envelope
rec=docs/results/runs/image_envelope
name=ppo_image_envelope_seed1
mkdir -p out/train
if [ -f $run/checkpoint.bin ]; then
  $pp train --resume --out $run --updates "$updates"
else
  $pp train --config configs/train_image_envelope.toml --seed 1 --updates "$updates" --out $run
fi
t_train=$(date +%s)
$pp export --checkpoint $run/best.bin --out $run/$name.hpp --arith fixed
$pp diagnose --checkpoint $run/best.bin --episodes 100 --threads 2 --out $run/diagnose
wall=$(( $(date +%s) - t0 ))
echo "train_shipped: wall time ${wall} s (build + training $(( t_train - t0 )) s, export and diagnosis $(( $(date +%s) - t_train )) s)" \
  | tee $run/wall_time.txt
if [ $install = 1 ]; then
  mkdir -p $rec
  cp $run/best.bin $run/config.toml $run/train.toml $run/train.csv $run/eval.csv $run/wall_time.txt $rec/
  cp $run/diagnose/aux_profile.csv $rec/
  # Exported from the recorded copy, so that the header's provenance names the file in the repository.
  $pp export --checkpoint $rec/best.bin --out flight/generated/$name.hpp --arith fixed
  echo "train_shipped: installed $rec/ and flight/generated/$name.hpp (rebuild to fly it)"
fi
