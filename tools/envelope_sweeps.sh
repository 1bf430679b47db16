#!/usr/bin/env bash
# The operating-envelope sweeps of docs/results.md: the shipped policy, the policy that
# shipped before it (trained at one sun and exposure) and the terrain-relative navigation
# baseline (trn-zemzev, 16 x 16 frames; its reference map shaded for the flight's sun, and
# for the nominal sun: the fair comparison for a policy that is not told the sun), over
#   sun elevation x azimuth (10, 20, 30, 45 deg x 120 .. 180 deg in 15 deg steps),
#   pixel noise, camera gain, boresight misalignment and altimeter bias (one at a time),
# EPISODES episodes per cell (default 40), the same scenarios in every cell.
# Writes out/sweeps/<name>/sweep.csv and .png, and the side-by-side figures
# out/sweeps/<parameter>.png. Usage: tools/envelope_sweeps.sh [EPISODES] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-40}
threads=${2:-2}
tools/build_pinpoint.sh >/dev/null
pp=build/release/bin/pinpoint
out=out/sweeps
mkdir -p $out
old=docs/results/runs/image_privileged/best.bin
sun=(--param camera.sun_elevation_deg=10,20,30,45 --param camera.sun_azimuth_deg=120,135,150,165,180)
nominal_map=(--set nav.map_sun_elevation_deg=30 --set nav.map_sun_azimuth_deg=150)
common=(--episodes "$episodes" --seed 1 --threads "$threads")

run() {  # name, then the sweep's arguments
  local name=$1
  shift
  echo "== $name" >&2
  $pp sweep "$@" "${common[@]}" --out $out/$name
}

run sun_policy --guidance policy "${sun[@]}"
run sun_policy_before --guidance policy --weights $old "${sun[@]}"
run sun_trn_flight_map --guidance trn-zemzev "${sun[@]}"
run sun_trn_nominal_map --guidance trn-zemzev "${sun[@]}" "${nominal_map[@]}"

one=(noise "camera.noise_sigma=0,0.01,0.02,0.03"
     gain "camera.exposure=0.4,0.45,0.5,0.55,0.6"
     boresight "envelope.boresight_sigma_deg=0,0.1,0.3,0.5"
     altimeter_bias "altimeter.bias_frac=-0.02,-0.01,0,0.01,0.02")
for ((i = 0; i < ${#one[@]}; i += 2)); do
  p=${one[i]}
  v=${one[i + 1]}
  run ${p}_policy --guidance policy --param "$v"
  run ${p}_policy_before --guidance policy --weights $old --param "$v"
  run ${p}_trn --guidance trn-zemzev --param "$v"
  python3 tools/report/sweep.py $out/${p}_policy/sweep.csv $out/${p}_policy_before/sweep.csv $out/${p}_trn/sweep.csv \
    $out/$p.png --labels "policy (shipped),policy (before: one sun and exposure),TRN + ZEM/ZEV (16 px)"
done
python3 tools/report/sweep.py $out/sun_policy/sweep.csv $out/sun_policy_before/sweep.csv \
  $out/sun_trn_nominal_map/sweep.csv $out/sun_trn_flight_map/sweep.csv $out/sun.png \
  --labels "policy (shipped),policy (before),TRN (map at the nominal sun),TRN (map at the flight's sun)"
echo "envelope_sweeps: figures in $out/*.png, tables in $out/*/sweep.csv" >&2
