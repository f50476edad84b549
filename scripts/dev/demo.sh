#!/usr/bin/env bash
# The main job: set up, build, then, with the committed model and no input data at all,
# synthesise an elderly walk around samples/paths/circle.json: out.bvh (loads in Blender) and
# out.png (a filmstrip of it). Then repair a corrupted golden take (needs the shared data):
# out/repaired.bvh, out/repair.png (clean, corrupted and repaired side by side) and metrics.
# Needs what scripts/dev/setup.sh installs (it runs it, so apt may ask for sudo); the build
# first, then under a minute.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
scripts/dev/setup.sh
scripts/dev/build.sh >/dev/null
"$bin/motion-synth" --style elderly --path samples/paths/circle.json -o out.bvh --report out.json
"$bin/motion-render" out.bvh --times 8 -o out.png
"$bin/motion-render" out.bvh -o out.gif
"$bin/motion-view" out.bvh -o out.html
echo "wrote out.bvh, out.png, out.gif and out.html (open it in a browser to play out.bvh; report: out.json)"

clean="$data/golden/dataset-2_walk_normal_013.bvh"
[ -f "$clean" ] || { echo "no shared data at $data: skipping the repair demo (set STRIDER_DATA)"; exit 0; }
mkdir -p out
"$bin/bvh-edit" "$clean" --corrupt 1 -o out/corrupted.bvh
"$bin/motion-repair" out/corrupted.bvh -o out/repaired.bvh --report out/repair-report.json
"$bin/motion-eval" out/repaired.bvh --reference "$clean" > out/metrics.json
"$bin/motion-eval" out/corrupted.bvh --reference "$clean" > out/metrics-corrupted.json
"$bin/motion-render" "$clean" out/corrupted.bvh out/repaired.bvh --times 6 -o out/repair.png
python3 - <<'PY' 2>/dev/null || true
import json
c = json.load(open("out/metrics-corrupted.json")); r = json.load(open("out/metrics.json"))
print(f"repair: MPJPE to the clean take {c['mpjpe_cm']:.1f} cm -> {r['mpjpe_cm']:.1f} cm; "
      f"foot skate {c['take']['foot_skate_cm_s']:.0f} -> {r['take']['foot_skate_cm_s']:.1f} cm/s "
      f"(clean {r['reference']['foot_skate_cm_s']:.1f})")
PY
echo "wrote out/repaired.bvh and out/repair.png"
