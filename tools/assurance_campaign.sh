#!/usr/bin/env bash
# The runtime-assurance fault campaign of docs/results.md ("Runtime assurance with the
# embedded terrain-relative navigator"): the shipped policy, float, seed 1, each fault
# with the monitor off and on (navigator on the map), 50 episodes per fault and the 200
# test episodes for the nominal row. Writes OUT/<case>_<off|on>/ (pinpoint eval's
# folders) and OUT/campaign.csv: per run the landed share, the position, velocity and
# fuel means, the switches by reason and, for the nominal row, the false switches (the
# fallback took over an episode the network alone lands).
#
# Usage: tools/assurance_campaign.sh [OUT]   (default out/assurance_campaign; a finished
#   run is kept: delete its folder to fly it again)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/assurance_campaign}
tools/build_pinpoint.sh
pp=build/release/bin/pinpoint
mkdir -p "$out"
cases=(
  "nominal|--episodes 200"
  "weight-flip|--episodes 50 --fault weight-flip@20"
  "stuck-thrust|--episodes 50 --fault stuck-thrust@20"
  "frozen-frame|--episodes 50 --fault frozen-frame@20+5"
  "sun-low|--episodes 50 --config configs/fault_sun_low.toml"
  "terrain-unseen|--episodes 50 --config configs/fault_terrain_unseen.toml"
)
for c in "${cases[@]}"; do
  name=${c%%|*}
  args=${c#*|}
  for a in off on; do
    dir=$out/${name}_$a
    if [ -f "$dir/summary.json" ]; then continue; fi
    # shellcheck disable=SC2086  # args is a list of options
    $pp eval --guidance policy --seed 1 --threads 2 --optimal none $args --assurance $a --out "$dir" >/dev/null
    echo "assurance_campaign: $name, monitor $a -> $dir"
  done
done
/usr/bin/env python3 - "$out" <<'EOF'
import csv, json, os, sys
from collections import Counter
out = sys.argv[1]
names = ["nominal", "weight-flip", "stuck-thrust", "frozen-frame", "sun-low", "terrain-unseen"]
rows = []
for name in names:
    off = {r["id"]: r for r in csv.DictReader(open(os.path.join(out, name + "_off", "episodes.csv")))}
    for a in ("off", "on"):
        d = os.path.join(out, f"{name}_{a}")
        s = json.load(open(os.path.join(d, "summary.json")))
        eps = list(csv.DictReader(open(os.path.join(d, "episodes.csv"))))
        switched = [e for e in eps if e.get("switch_reason")]
        reasons = Counter(e["switch_reason"] for e in switched)
        false = sum(1 for e in switched if off[e["id"]]["success"] == "1") if name == "nominal" else ""
        rows.append({"case": name, "monitor": a, "episodes": s["episodes"],
                     "landed": f"{s['success_rate']:.3f}", "pos_mean_m": f"{s['pos_err_m']['mean']:.2f}",
                     "vel_mean_mps": f"{s['vel_err_ms']['mean']:.2f}", "fuel_mean_kg": f"{s['fuel_kg']['mean']:.1f}",
                     "switches": len(switched), "false_switches": false,
                     "reasons": " ".join(f"{k}:{v}" for k, v in sorted(reasons.items()))})
tmp = os.path.join(out, "campaign.csv.tmp")
with open(tmp, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
os.replace(tmp, os.path.join(out, "campaign.csv"))
for r in rows:
    print(f"{r['case']:15s} {r['monitor']:3s} landed {float(r['landed']) * 100:5.1f} %  pos {r['pos_mean_m']:>7s} m  "
          f"vel {r['vel_mean_mps']:>5s} m/s  fuel {r['fuel_mean_kg']:>6s} kg  switches {r['switches']} "
          f"{('false ' + str(r['false_switches'])) if r['false_switches'] != '' else ''} {r['reasons']}")
print(f"assurance_campaign: {os.path.join(out, 'campaign.csv')}")
EOF
