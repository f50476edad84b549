#!/usr/bin/env bash
# The main job for now: set up, build, then repair a corrupted golden take with the committed
# model and show it. Writes out/corrupted.bvh, out/repaired.bvh (loads in Blender),
# out/repair-report.json, out/metrics.json and out/repair.png (clean, corrupted and repaired
# side by side).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh >/dev/null
data="${STRIDER_DATA:-../shared/data}"
bin="${BUILD_DIR:-build}/apps"
clean="$data/golden/dataset-2_walk_normal_013.bvh"
mkdir -p out
"$bin/bvh-edit" "$clean" --corrupt 1 -o out/corrupted.bvh
"$bin/motion-repair" out/corrupted.bvh -o out/repaired.bvh --report out/repair-report.json
"$bin/motion-eval" out/repaired.bvh --reference "$clean" > out/metrics.json
"$bin/motion-eval" out/corrupted.bvh --reference "$clean" > out/metrics-corrupted.json
"$bin/motion-render" "$clean" out/corrupted.bvh out/repaired.bvh --times 6 -o out/repair.png
python3 - <<'PY' 2>/dev/null || true
import json
c = json.load(open("out/metrics-corrupted.json")); r = json.load(open("out/metrics.json"))
print(f"MPJPE to the clean take: corrupted {c['mpjpe_cm']:.1f} cm -> repaired {r['mpjpe_cm']:.1f} cm; "
      f"foot skate {c['take']['foot_skate_cm_s']:.0f} -> {r['take']['foot_skate_cm_s']:.1f} cm/s "
      f"(clean {r['reference']['foot_skate_cm_s']:.1f})")
PY
echo "wrote out/repaired.bvh and out/repair.png"
