#!/usr/bin/env bash
# Reproduces the shipped image policy end to end: the privileged training run of
# configs/train_image_hold_sat_bias1.toml, seed 2 (DAgger from the probing lean
# teacher with the terminal hold, which opens every descent with a 1 s full-thrust
# vertical burn, acts on an engine failure once it shows, takes ZEM/ZEV's time to go of
# least propellant and holds the target's 1 m/s descent below 5 m; the labels saturated
# to the thrust the teacher's command delivers; half the training episodes with a
# vertical failure; the auxiliary state and failure heads and the asymmetric critic,
# across the operating envelope with every sun of the grid drawn equally often and an
# altimeter scale error of N(0, 1 %), the frames standardised by the flight module, the
# network told its previous command, the sun, the vertical acceleration residual and the
# terminal altitude; one `pinpoint train`), the pick of its candidate checkpoints on validation episodes (`pinpoint
# select`: the run's world, the embedded defaults and the low-sun world
# configs/validate_low_sun.toml, seed 2), the state read-out fitted to the pick
# (`pinpoint readout`: the network's position and velocity estimate, flight telemetry),
# the export of the pick with it to a flight weight header and the auxiliary head's
# error profile.
# Prints and records the wall time.
#
# Usage: tools/train_shipped.sh [--install] [UPDATES]   (default 1800 updates)
#   Everything is written under out/train/image_hold_sat_bias1_s2/ (a killed run resumes);
#   the recorded run docs/results/runs/image_hold_sat_bias1_s2/ and the shipped header
#   flight/generated/ppo_image_hold_sat_bias1_seed2.hpp are replaced only with --install.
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
run=out/train/image_hold_sat_bias1_s2
rec=docs/results/runs/image_hold_sat_bias1_s2
name=ppo_image_hold_sat_bias1_seed2
mkdir -p out/train
if [ -f $run/checkpoint.bin ]; then
  $pp train --resume --out $run --updates "$updates"
else
  $pp train --config configs/train_image_hold_sat_bias1.toml --seed 2 --updates "$updates" --out $run
fi
t_train=$(date +%s)
$pp select --run $run --world run --world defaults --world configs/validate_low_sun.toml --threads 2
t_select=$(date +%s)
$pp readout --checkpoint $run/selected.bin --threads 2 --out $run/readout
$pp export --checkpoint $run/readout/readout.bin --out $run/$name.hpp --arith fixed
$pp diagnose --checkpoint $run/selected.bin --episodes 100 --threads 2 --out $run/diagnose
wall=$(( $(date +%s) - t0 ))
echo "train_shipped: wall time ${wall} s (build + training $(( t_train - t0 )) s, selection $(( t_select - t_train )) s," \
  "read-out, export and diagnosis $(( $(date +%s) - t_select )) s)" | tee $run/wall_time.txt
if [ $install = 1 ]; then
  mkdir -p $rec
  cp $run/selected.bin $run/selection.csv $run/config.toml $run/train.toml $run/train.csv $run/eval.csv \
    $run/wall_time.txt $rec/
  cp $run/diagnose/aux_profile.csv $rec/
  mkdir -p $rec/readout
  cp $run/readout/readout.bin $run/readout/readout_profile.csv $rec/readout/
  # Exported from the recorded copy, so that the header's provenance names the file in the repository.
  $pp export --checkpoint $rec/readout/readout.bin --out flight/generated/$name.hpp --arith fixed
  echo "train_shipped: installed $rec/ and flight/generated/$name.hpp (rebuild to fly it)"
fi
