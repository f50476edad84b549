#!/usr/bin/env bash
# The repair benchmark of issue 5: every validation take of the default model (takes it never
# saw in training) corrupted by `bvh-edit --corrupt SEED` (Gaussian noise of 3 degrees on every
# rotation channel of every frame, 30-degree spikes on one random joint in 2 % of the frames;
# the seed is the take's number in the list), repaired with configs/repair.json, and measured
# against the clean take with motion-eval. Prints a Markdown table and the aggregate; the
# per-take JSON is under runs/eval-repair/.
# Usage: scripts/eval-repair.sh [MAX_TAKES]   (default: all validation takes)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/apps"
data="${STRIDER_DATA:-../shared/data}"
model="${MODEL:-samples/models/bandai-locomotion.ckpt}"
max="${1:-0}"
out=runs/eval-repair
mkdir -p "$out"
[ -f runs/bandai-locomotion.clips.bin ] ||
  "$bin/motion-prep" -q -o runs/bandai-locomotion.clips.bin "$data/bandai-locomotion"
"$bin/motion-eval" --model "$model" --clips runs/bandai-locomotion.clips.bin > "$out/model.json"
mapfile -t takes < <(python3 -c "import json,sys; print('\n'.join(json.load(open('$out/model.json'))['files']))")
n=0
for take in "${takes[@]}"; do
  n=$((n + 1))
  [ "$max" -gt 0 ] && [ "$n" -gt "$max" ] && break
  name=$(basename "$take" .bvh)
  "$bin/bvh-edit" "$take" --corrupt "$n" -o "$out/$name.corrupt.bvh"
  "$bin/motion-repair" -q --model "$model" "$out/$name.corrupt.bvh" -o "$out/$name.repaired.bvh" --report "$out/$name.report.json"
  "$bin/motion-eval" "$out/$name.corrupt.bvh" --reference "$take" > "$out/$name.corrupt.eval.json"
  "$bin/motion-eval" "$out/$name.repaired.bvh" --reference "$take" > "$out/$name.repaired.eval.json"
done
python3 - "$out" "$n" "$max" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
rows = []
for report in sorted(glob.glob(f"{out}/*.report.json")):
    name = os.path.basename(report)[: -len(".report.json")]
    r = json.load(open(report))
    c = json.load(open(f"{out}/{name}.corrupt.eval.json"))
    p = json.load(open(f"{out}/{name}.repaired.eval.json"))
    rows.append(dict(name=name, frames=r["frames"], corrupt=c["mpjpe_cm"], repaired=p["mpjpe_cm"],
                     skate=p["take"]["foot_skate_cm_s"], clean_skate=p["reference"]["foot_skate_cm_s"],
                     bone0=r["costs"]["projected"]["bone_length_error_cm"], bone=r["costs"]["repaired"]["bone_length_error_cm"],
                     path=p["root_path_error_m"], ms=r["ms"]["total"]))
print("| take | frames | MPJPE corrupted (cm) | MPJPE repaired (cm) | ratio | skate repaired / clean (cm/s) | bone error before IK, projection / repaired (cm) | root path (m) | ms |")
print("|---|---|---|---|---|---|---|---|---|")
for x in rows:
    print(f"| {x['name']} | {x['frames']} | {x['corrupt']:.2f} | {x['repaired']:.2f} | {x['repaired'] / x['corrupt']:.2f} | "
          f"{x['skate']:.1f} / {x['clean_skate']:.1f} | {x['bone0']:.3f} / {x['bone']:.3f} | {x['path']:.3f} | {x['ms']:.0f} |")
mean = lambda k: statistics.mean(x[k] for x in rows)
print()
print(f"takes: {len(rows)}")
print(f"MPJPE: corrupted {mean('corrupt'):.2f} cm, repaired {mean('repaired'):.2f} cm, ratio of means {mean('repaired') / mean('corrupt'):.3f}, "
      f"worst take ratio {max(x['repaired'] / x['corrupt'] for x in rows):.3f} (goal <= 0.50)")
print(f"foot skate: repaired {mean('skate'):.2f} cm/s, clean {mean('clean_skate'):.2f} cm/s, difference {mean('skate') - mean('clean_skate'):+.2f} "
      f"(goal <= +2); takes over clean + 2: {sum(x['skate'] > x['clean_skate'] + 2 for x in rows)}")
print(f"bone-length error before IK: projection {mean('bone0'):.3f} cm, repaired {mean('bone'):.3f} cm, reduced {mean('bone0') / mean('bone'):.1f}x (goal >= 5x)")
print(f"root path error {mean('path'):.3f} m; repair time median {statistics.median(x['ms'] for x in rows):.0f} ms")
PY
