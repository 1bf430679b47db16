#!/usr/bin/env bash
# Reproduces the landing tables and figures of docs/results.md: the same 200 test
# episodes (seed 1, all dispersions, embedded defaults) flown by the ZEM/ZEV baseline,
# the state-mode policies of the recorded runs (GRU and its feed-forward ablation,
# docs/results/runs/*/best.bin), the image policies through the flight module: the
# reward-only PPO run (its float blob), the privileged run at the end of its DAgger phase
# (update 1800) and at its best evaluation in the PPO fine-tuning phase (update 1825), its
# best.bin (update 1275, the policy shipped before), and the shipped policy (trained
# across the operating envelope, docs/results/runs/image_envelope/) in float and fixed
# point; then one report (out/results/report.md) with the
# split by engine failure, the learning curves of the recorded runs and the auxiliary
# head's error against altitude. Also the fuel optimum of every scenario (the reference of
# the fuel columns), the failure-adaptive guidance, the state-mode GRU trained to adapt
# (docs/results/runs/state_adapt/) and the meta-learning ablation over three seeds per
# arm (tools/report/seeds.py), and the terrain-relative navigation rows. Measured in
# parts on 2 cores: the optimum of the 200 scenarios about 5 min, the other evaluations
# about 5 min, plus the TRN evaluations (trn-zemzev about 2 min each, trn-adaptive about
# 13 min each on 2 threads under load) and the navigation profile.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
out=out/results
runs=docs/results/runs
common=(--episodes 200 --seed 1 "$@")
$pp optimal "${common[@]}" --out $out/optimal
common+=(--optimal $out/optimal/optimal.csv)
$pp eval --guidance zemzev "${common[@]}" --trajectories --out $out/zemzev
$pp eval --guidance adaptive "${common[@]}" --out $out/adaptive
adapt=$runs/state_adapt
for arm in gru ff; do
  for s in 1 2 3; do
    $pp eval --guidance policy --weights $adapt/${arm}_s$s.bin "${common[@]}" --out $out/adapt-${arm}-s$s
  done
done
$pp eval --guidance policy --weights $runs/state_gru/best.bin "${common[@]}" --trajectories --out $out/state-gru
$pp eval --guidance policy --weights $runs/state_ff/best.bin "${common[@]}" --out $out/state-ff
$pp eval --guidance policy --weights $runs/image/ppo_image_seed1.blob "${common[@]}" --out $out/image-ppo
$pp eval --guidance policy --weights $runs/image_privileged/dagger_upd1800.bin "${common[@]}" --out $out/image-dagger1800
$pp eval --guidance policy --weights $runs/image_privileged/ppo_upd1825.bin "${common[@]}" --out $out/image-ppo1825
$pp eval --guidance policy --weights $runs/image_privileged/best.bin "${common[@]}" --out $out/image-privileged-1275
$pp eval --guidance policy --arith float "${common[@]}" --trajectories --out $out/image-float
$pp eval --guidance policy --arith fixed "${common[@]}" --out $out/image-fixed
# The classical image-based baseline: terrain-relative navigation + ZEM/ZEV or the
# adaptive guidance on its estimate.
$pp eval --guidance trn-zemzev "${common[@]}" --out $out/trn-zemzev-16
$pp eval --guidance trn-zemzev --config configs/camera_64px.toml "${common[@]}" --out $out/trn-zemzev-64
$pp eval --guidance trn-adaptive "${common[@]}" --out $out/trn-adaptive-16
$pp eval --guidance trn-adaptive --config configs/camera_64px.toml "${common[@]}" --out $out/trn-adaptive-64
# 16 px on the defaults (fix_sigma_scale 4), 64 and 256 px with the 64 px camera's settings (1).
$pp nav-profile --sizes 16 --episodes 20 --seed 1 --out $out/nav-profile-16
$pp nav-profile --sizes 64,256 --episodes 20 --seed 1 --config configs/camera_64px.toml --out $out/nav-profile-64-256
/usr/bin/python3 tools/report/report.py --out $out --title "pinpoint results (200 test episodes, seed 1)" \
  --optimal $out/optimal/optimal.csv \
  --run "ZEM/ZEV (true state)=$out/zemzev" \
  --run "adaptive (true state, identifies the failure)=$out/adaptive" \
  --run "state mode, GRU trained to adapt (seed 1)=$out/adapt-gru-s1" \
  --run "state mode, feed-forward trained to adapt (seed 1)=$out/adapt-ff-s1" \
  --run "state mode, GRU=$out/state-gru" \
  --run "state mode, feed-forward=$out/state-ff" \
  --run "image mode, reward-only PPO=$out/image-ppo" \
  --run "image mode, privileged, end of DAgger (update 1800)=$out/image-dagger1800" \
  --run "image mode, privileged, + PPO fine-tuning (update 1825)=$out/image-ppo1825" \
  --run "image mode, privileged, one sun and exposure (shipped before, update 1275)=$out/image-privileged-1275" \
  --run "image mode, privileged across the envelope (shipped), float=$out/image-float" \
  --run "image mode, privileged across the envelope (shipped), fixed=$out/image-fixed" \
  --run "TRN + ZEM/ZEV, 16 x 16 frames=$out/trn-zemzev-16" \
  --run "TRN + ZEM/ZEV, 64 x 64 frames=$out/trn-zemzev-64" \
  --run "TRN + adaptive, 16 x 16 frames=$out/trn-adaptive-16" \
  --run "TRN + adaptive, 64 x 64 frames=$out/trn-adaptive-64" \
  --train "state GRU=$runs/state_gru/train.csv" \
  --train "state feed-forward=$runs/state_ff/train.csv" \
  --train "image, reward-only PPO=$runs/image/train.csv" \
  --train "image, privileged=$runs/image_privileged/train.csv" \
  --train "image, privileged across the envelope=$runs/image_envelope/train.csv" \
  --aux "image, privileged (shipped checkpoint)=$runs/image_privileged/aux_profile.csv"
/usr/bin/python3 tools/report/seeds.py --out $out/ablation.md \
  --arm "GRU=$out/adapt-gru-s1,$out/adapt-gru-s2,$out/adapt-gru-s3" \
  --arm "feed-forward=$out/adapt-ff-s1,$out/adapt-ff-s2,$out/adapt-ff-s3"
