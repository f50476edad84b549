#!/usr/bin/env bash
# The main job: set up, build the tools it runs (not the tests), then, with the committed model
# and no input data at all, synthesise an elderly walk around samples/paths/circle.json:
# out.bvh (loads in Blender), out.png (a filmstrip), out.gif and out.html (a player). Then, with
# the shared data, repair a corrupted golden take: out/repaired.bvh, out/repair.png (clean,
# corrupted and repaired side by side) and metrics. Prints a line per stage with the time since
# the start, and every file it wrote at the end.
# Needs what scripts/dev/setup.sh installs (it runs it, so apt may ask for sudo); on 2 cores
# about 5 minutes from a fresh clone (most of it the build), under a minute once built.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
start=$SECONDS
stage() { printf '[%2d:%02d] %s\n' $(((SECONDS - start) / 60)) $(((SECONDS - start) % 60)) "$*"; }
wrote=()

stage "setting up (scripts/dev/setup.sh)"
scripts/dev/setup.sh
tools=(motion-synth motion-render motion-view bvh-edit motion-repair motion-eval)
stage "building ${tools[*]} in $BUILD_DIR (log: $BUILD_DIR/demo-build.log)"
mkdir -p "$BUILD_DIR"
if ! { cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" &&
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target "${tools[@]}"; } > "$BUILD_DIR/demo-build.log" 2>&1; then
  tail -20 "$BUILD_DIR/demo-build.log" >&2
  echo "error: the build failed (the whole log: $BUILD_DIR/demo-build.log)" >&2
  exit 1
fi

stage "synthesising an elderly walk around samples/paths/circle.json"
"$bin/motion-synth" --style elderly --path samples/paths/circle.json -o out.bvh --report out.json
wrote+=(out.bvh out.json)
stage "drawing it: a filmstrip, an animation and a player page"
"$bin/motion-render" out.bvh --times 8 -o out.png
"$bin/motion-render" out.bvh -o out.gif
"$bin/motion-view" out.bvh -o out.html
wrote+=(out.png out.gif out.html)

clean="$data/golden/dataset-2_walk_normal_013.bvh"
if [ -f "$clean" ]; then
  stage "corrupting a golden walk and repairing it"
  mkdir -p out
  "$bin/bvh-edit" "$clean" --corrupt 1 -o out/corrupted.bvh
  "$bin/motion-repair" out/corrupted.bvh -o out/repaired.bvh --report out/repair-report.json
  "$bin/motion-eval" out/repaired.bvh --reference "$clean" > out/metrics.json
  "$bin/motion-eval" out/corrupted.bvh --reference "$clean" > out/metrics-corrupted.json
  "$bin/motion-render" "$clean" out/corrupted.bvh out/repaired.bvh --times 6 -o out/repair.png
  wrote+=(out/corrupted.bvh out/repaired.bvh out/repair-report.json out/metrics.json
    out/metrics-corrupted.json out/repair.png)
  python3 - << 'PY' || true
import json
c = json.load(open("out/metrics-corrupted.json")); r = json.load(open("out/metrics.json"))
print(f"repair: MPJPE to the clean take {c['mpjpe_cm']:.1f} cm -> {r['mpjpe_cm']:.1f} cm; "
      f"worst foot joint's weighted skate {c['take']['foot_skate_weighted_worst_cm_s']:.0f} -> "
      f"{r['take']['foot_skate_weighted_worst_cm_s']:.1f} cm/s "
      f"(clean {r['reference']['foot_skate_weighted_worst_cm_s']:.1f})")
PY
else
  stage "no shared data at $data: the repair is left out (set STRIDER_DATA)"
fi

stage "done; wrote:"
for f in "${wrote[@]}"; do printf '  %s\n' "$f"; done
echo "Open out.html in a browser to play out.bvh; out.bvh imports in Blender (File > Import > BVH)."
