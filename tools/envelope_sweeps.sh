#!/usr/bin/env bash
# The operating-envelope sweeps of docs/results.md: the shipped policy, the policy that
# shipped before it (ZEM/ZEV-taught across the envelope, no context inputs) and the terrain-relative navigation
# baseline (trn-zemzev, 16 x 16 frames; its reference map shaded for the flight's sun, and
# for the nominal sun: the fair comparison for a policy that is not told the sun), over
#   sun elevation x azimuth (10, 20, 30, 45 deg x 120 .. 180 deg in 15 deg steps),
#   pixel noise, camera gain, boresight misalignment and altimeter bias (one at a time),
# EPISODES episodes per cell for the policies' sun grid (default 40) and OTHER for the
# other sweeps (default 20), the same scenarios in every cell.
# Writes out/sweeps/<name>/sweep.csv and .png, and the side-by-side figures
# out/sweeps/<parameter>.png. A sweep whose sweep.csv is there is kept (FORCE=1 flies
# them all again). Usage: tools/envelope_sweeps.sh [EPISODES] [OTHER] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-40}
other=${2:-20}
threads=${3:-2}
tools/build_pinpoint.sh >/dev/null
pp=build/release/bin/pinpoint
out=out/sweeps
mkdir -p $out
old=docs/results/runs/image_envelope/best.bin
sun=(--param camera.sun_elevation_deg=10,20,30,45 --param camera.sun_azimuth_deg=120,135,150,165,180)
nominal_map=(--set nav.map_sun_elevation_deg=30 --set nav.map_sun_azimuth_deg=150)
run() {  # name, episodes, then the sweep's arguments
  local name=$1 n=$2
  shift 2
  if [ -f $out/$name/sweep.csv ] && [ "${FORCE:-0}" != 1 ]; then
    echo "== $name: kept from an earlier run (FORCE=1 flies it again)" >&2
    return
  fi
  echo "== $name" >&2
  $pp sweep "$@" --episodes "$n" --seed 1 --threads "$threads" --out $out/$name
}

run sun_policy "$episodes" --guidance policy "${sun[@]}"
run sun_policy_before "$episodes" --guidance policy --weights $old "${sun[@]}"
run sun_trn_nominal_map "$other" --guidance trn-zemzev "${sun[@]}" "${nominal_map[@]}"
run sun_trn_flight_map "$other" --guidance trn-zemzev "${sun[@]}"

one=(noise "camera.noise_sigma=0,0.01,0.02,0.03"
     gain "camera.exposure=0.4,0.45,0.5,0.55,0.6"
     boresight "envelope.boresight_sigma_deg=0,0.1,0.3,0.5"
     altimeter_bias "altimeter.bias_frac=-0.02,-0.01,0,0.01,0.02")
for ((i = 0; i < ${#one[@]}; i += 2)); do
  p=${one[i]}
  v=${one[i + 1]}
  run ${p}_policy "$other" --guidance policy --param "$v"
  run ${p}_policy_before "$other" --guidance policy --weights $old --param "$v"
  run ${p}_trn "$other" --guidance trn-zemzev --param "$v"
  /usr/bin/python3 tools/report/sweep.py $out/${p}_policy/sweep.csv $out/${p}_policy_before/sweep.csv $out/${p}_trn/sweep.csv \
    $out/$p.png --labels "policy (shipped),policy (before: ZEM/ZEV-taught),TRN + ZEM/ZEV (16 px)"
done
/usr/bin/python3 tools/report/sweep.py $out/sun_policy/sweep.csv $out/sun_policy_before/sweep.csv \
  $out/sun_trn_nominal_map/sweep.csv $out/sun_trn_flight_map/sweep.csv $out/sun.png \
  --labels "policy (shipped),policy (before),TRN (map at the nominal sun),TRN (map at the flight's sun)"
echo "envelope_sweeps: figures in $out/*.png, tables in $out/*/sweep.csv" >&2
