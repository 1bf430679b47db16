#!/usr/bin/env bash
# The main job on the embedded defaults: installs what is missing, builds, solves the
# fuel-optimal descent of each of the 100 scenarios (all dispersions), flies them with the
# ZEM/ZEV baseline, the failure-adaptive guidance and the shipped policy through the
# flight module in float and in fixed point, and in float with the runtime monitor on
# (docs/icd.md §12), then writes the landing report (Markdown +
# PNG figures, fuel against the optimum, the split per failed axis, the learning curves
# of the recorded training run of the shipped policy) and prints its path. Results in
# out/main/. Extra arguments (--episodes, --seed, --config, --threads) go to
# pinpoint optimal and pinpoint eval.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
out=out/main
common=(--episodes 100 --seed 1 "$@")
$pp optimal "${common[@]}" --out $out/optimal
common+=(--optimal $out/optimal/optimal.csv)
$pp eval --guidance zemzev "${common[@]}" --trajectories --out $out/zemzev
$pp eval --guidance adaptive "${common[@]}" --out $out/adaptive
$pp eval --guidance policy --arith float "${common[@]}" --trajectories --out $out/policy-float
$pp eval --guidance policy --arith fixed "${common[@]}" --out $out/policy-fixed
$pp eval --guidance policy --arith float --assurance on "${common[@]}" --out $out/policy-assured
# The camera's view of episode 0 (16 px, as the policy sees it, and 256 px companions).
$pp render --guidance zemzev --id 0 --seed 1 --every 25 --companion 256 --out $out/frames >/dev/null
weights=$(sed -n 's/.*"guidance": "policy \([^ ]*\) float".*/\1/p' $out/policy-float/summary.json)
/usr/bin/python3 tools/report/report.py --out $out --title "pinpoint landing report (embedded defaults, seed 1)" \
  --optimal $out/optimal/optimal.csv \
  --run "ZEM/ZEV (true state)=$out/zemzev" \
  --run "adaptive (true state, identifies the failure)=$out/adaptive" \
  --run "policy $weights, float=$out/policy-float" \
  --run "policy $weights, fixed=$out/policy-fixed" \
  --run "policy $weights, float, runtime monitor on=$out/policy-assured" --frames $out/frames \
  --train "training run of the shipped policy=docs/results/runs/image_hold_sat_bias1_s2/train.csv" \
  --aux "shipped policy's auxiliary state head=docs/results/runs/image_hold_sat_bias1_s2/aux_profile.csv" \
  --aux "shipped policy's state read-out (flight telemetry)=docs/results/runs/image_hold_sat_bias1_s2/readout/readout_profile.csv" \
  --note "Policy weights: flight/generated/$weights.hpp (see docs/results.md for how they were made)."
