#!/usr/bin/env bash
# The synthesis benchmark of issue 6 on takes the default model never saw in training (its
# validation takes): for each pair of a walk A in a non-normal style and a normal walk B (both
# validation takes), motion-synth A's style along B's path with the seed's method, and every
# sample path spec in every style of the model's bank. Measured with motion-synth's report and
# motion-eval. Prints Markdown tables and the aggregates; JSON under runs/eval-synth/.
# Usage: scripts/eval-synth.sh [MAX_PAIRS]   (default 12)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/apps"
data="${STRIDER_DATA:-../shared/data}"
model="${MODEL:-samples/models/bandai-locomotion.ckpt}"
max="${1:-12}"
out=runs/eval-synth
rm -rf "$out" && mkdir -p "$out"
[ -f runs/bandai-locomotion.clips.bin ] ||
  "$bin/motion-prep" -q -o runs/bandai-locomotion.clips.bin "$data/bandai-locomotion"
"$bin/motion-eval" --model "$model" --clips runs/bandai-locomotion.clips.bin > "$out/model.json"
mapfile -t pairs < <(python3 - "$out/model.json" "$max" <<'PY'
import json, re, sys
files = json.load(open(sys.argv[1]))["files"]
walks = [f for f in files if re.search(r"_walk_", f)]
normal = [f for f in walks if "_normal_" in f]
styled = [f for f in walks if "_normal_" not in f]
for i, a in enumerate(styled[: int(sys.argv[2])]):
    print(a, normal[i % len(normal)])
PY
)
for pair in "${pairs[@]}"; do
  read -r a b <<< "$pair"
  name="$(basename "$a" .bvh)__$(basename "$b" .bvh)"
  "$bin/motion-synth" -q --model "$model" --content "$a" --path "$b" -o "$out/$name.bvh" --report "$out/$name.report.json"
  "$bin/motion-eval" "$out/$name.bvh" --reference "$b" > "$out/$name.path.json"
  "$bin/motion-eval" "$out/$name.bvh" --reference "$a" > "$out/$name.style.json"
  "$bin/motion-eval" "$b" --reference "$a" > "$out/$name.baseline.json"
done
for spec in samples/paths/*.json; do
  for style in $("$bin/motion-synth" --model "$model" --list-styles); do
    name="spec_$(basename "$spec" .json)_$style"
    "$bin/motion-synth" -q --model "$model" --style "$style" --path "$spec" -o "$out/$name.bvh" --report "$out/$name.report.json"
    "$bin/motion-eval" "$out/$name.bvh" > "$out/$name.self.json"
  done
done
python3 - "$out" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
load = lambda p: json.load(open(p))
rows = []
for rep in sorted(glob.glob(f"{out}/*__*.report.json")):
    n = rep[: -len(".report.json")]
    r, p, s, b = load(rep), load(n + ".path.json"), load(n + ".style.json"), load(n + ".baseline.json")
    rows.append(dict(name=os.path.basename(n), gram=r["scores"]["style_distance"], gram0=r["scores"]["path_clip_style_distance"],
                     pose=s["pose_statistics_distance"], pose0=b["pose_statistics_distance"], path=p["root_path_error_m"],
                     heading=p["heading_error_median_deg"], skate=p["take"]["foot_skate_cm_s"], skate0=p["reference"]["foot_skate_cm_s"],
                     bone=p["bone_length_error_cm"], ms=r["ms"]["total"]))
print("| A (content) __ B (path) | Gram dist to A (B's) | pose-stat dist to A (B's) | root path m | heading ° | skate cm/s (B's) | ms |")
print("|---|---|---|---|---|---|---|")
for x in rows:
    print(f"| {x['name']} | {x['gram']:.3f} ({x['gram0']:.3f}) | {x['pose']:.4f} ({x['pose0']:.4f}) | {x['path']:.3f} | {x['heading']:.2f} | "
          f"{x['skate']:.1f} ({x['skate0']:.1f}) | {x['ms']:.0f} |")
m = lambda k: statistics.mean(x[k] for x in rows)
print(f"\npairs: {len(rows)}")
print(f"style, Gram: output {m('gram'):.3f} vs B {m('gram0'):.3f} (ratio {m('gram') / m('gram0'):.2f}, worst pair {max(x['gram'] / x['gram0'] for x in rows):.2f}; goal <= 0.50)")
print(f"style, pose statistics: output {m('pose'):.4f} vs B {m('pose0'):.4f} (ratio {m('pose') / m('pose0'):.2f}, worst pair {max(x['pose'] / x['pose0'] for x in rows):.2f}; goal <= 0.50)")
print(f"path: mean distance {m('path'):.3f} m (worst {max(x['path'] for x in rows):.3f}; goal <= 0.15), median heading error {m('heading'):.2f} deg (worst {max(x['heading'] for x in rows):.2f}; goal <= 10)")
print(f"feet: skate {m('skate'):.2f} cm/s vs B {m('skate0'):.2f} (goal <= B + 2); pairs over: {sum(x['skate'] > x['skate0'] + 2 for x in rows)}")
print(f"time: median {statistics.median(x['ms'] for x in rows):.0f} ms")
specs = []
for rep in sorted(glob.glob(f"{out}/spec_*.report.json")):
    n = rep[: -len(".report.json")]
    r, s = load(rep), load(n + ".self.json")
    specs.append(dict(name=os.path.basename(n)[5:], path=r["scores"]["written_path_error_m"], speed=r["scores"]["written_speed_ratio"],
                      gram=r["scores"]["style_distance"], skate=s["foot_skate_cm_s"]))
print("\n| path spec, style | root path m | speed ratio | Gram dist to style | skate cm/s |")
print("|---|---|---|---|---|")
for x in specs:
    print(f"| {x['name']} | {x['path']:.3f} | {x['speed']:.3f} | {x['gram']:.3f} | {x['skate']:.1f} |")
print(f"\npath specs: worst mean distance {max(x['path'] for x in specs):.3f} m (goal <= 0.2), speed ratio {min(x['speed'] for x in specs):.3f}-{max(x['speed'] for x in specs):.3f} (goal within 0.9-1.1)")
PY
