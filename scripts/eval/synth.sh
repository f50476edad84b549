#!/usr/bin/env bash
# The synthesis benchmark on takes the default model never saw in training (its
# validation takes): for each pair of a walk A in a non-normal style and a normal walk B (both
# validation takes), motion-synth A's style along B's path with the seed's method, and every
# sample path spec in every style of the model's bank. Measured with motion-synth's report and
# motion-eval, and judged by the model's style and content classifier (motion-eval --classify):
# style and content accuracy of the outputs (Aberman et al. 2020, Motion Puzzle), the classifier
# on the held-out real takes, and the posture-only baseline (the style's mean posture pasted on
# the path take: B for a pair, the normal-style output for a path spec). Skate, foot-speed jump
# and jerk at the sources' frame rate (outputs resampled to 30 fps) against the source clips (A
# and B for a pair, the style's held-out walks for a path spec), the skate per foot joint
# (each ankle and toe against the same joint of the sources: their mean for a path spec, the
# worse source for a pair); "n/a" where motion-eval gives no such key. Prints Markdown tables and the aggregates; JSON under runs/eval-synth/.
# Needs the build and the shared data; about ten minutes with the default 12 pairs.
# Usage: scripts/eval/synth.sh [MAX_PAIRS]   (default 12)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
max="${1:-12}"
out=runs/eval-synth
rm -rf "$out" && mkdir -p "$out"
# The default model's own clip set, so that its validation takes are the ones it never saw.
clips="$(scripts/model/default-clips.sh)"
"$bin/motion-eval" --model "$model" --clips "$clips" > "$out/model.json"
python3 - "$out/model.json" > "$out/heldout.txt" <<'PY'
import json, sys
for f in json.load(open(sys.argv[1]))["files"]:
    print(f)
PY
mapfile -t heldout < "$out/heldout.txt"
"$bin/motion-eval" --model "$model" --classify "${heldout[@]}" > "$out/heldout.classify.json"
mapfile -t pairs < <(python3 - "$out/model.json" "$max" <<'PY'
import json, re, sys
files = json.load(open(sys.argv[1]))["files"]
# Straight walks first, then turning ones (the held-out takes may hold no straight normal walk).
walks = sorted((f for f in files if re.search(r"_walk(-turn-(left|right))?_", f)),
               key=lambda f: ("-turn-" in f, f))
normal = [f for f in walks if "_normal_" in f]
styled = [f for f in walks if "_normal_" not in f]
for i, a in enumerate(styled[: int(sys.argv[2])]):
    print(a, normal[i % len(normal)])
PY
)
# The styles of the bank with a typical walking speed (a style without stepping takes cannot
# walk a path spec that gives no speed).
styles() { "$bin/motion-synth" --model "$model" --list-styles | awk '/ m\/s/ {print $1}'; }
for pair in "${pairs[@]}"; do
  read -r a b <<< "$pair"
  name="$(basename "$a" .bvh)__$(basename "$b" .bvh)"
  "$bin/motion-synth" -q --model "$model" --content "$a" --path "$b" -o "$out/$name.bvh" --report "$out/$name.report.json"
  "$bin/motion-eval" "$out/$name.bvh" --reference "$b" > "$out/$name.path.json"
  "$bin/motion-eval" "$out/$name.bvh" --reference "$a" > "$out/$name.style.json"
  "$bin/motion-eval" "$b" --reference "$a" > "$out/$name.baseline.json"
  "$bin/bvh-edit" -q "$out/$name.bvh" --fps 30 -o "$out/$name.30.bvh"
  "$bin/motion-eval" "$out/$name.30.bvh" > "$out/$name.m30.json"
  "$bin/motion-eval" "$a" > "$out/$name.srcA.json"
  "$bin/motion-eval" "$b" > "$out/$name.srcB.json"
  style_a=$(basename "$a" .bvh | cut -d_ -f3)
  "$bin/motion-eval" --model "$model" --classify "$out/$name.bvh" > "$out/$name.classify.json"
  "$bin/motion-eval" --model "$model" --classify "$b" --posture "$style_a" > "$out/$name.posture.json"
done
for spec in samples/paths/*.json; do
  for style in $(styles); do
    name="spec_$(basename "$spec" .json)_$style"
    "$bin/motion-synth" -q --model "$model" --style "$style" --path "$spec" -o "$out/$name.bvh" --report "$out/$name.report.json"
    "$bin/motion-eval" "$out/$name.bvh" > "$out/$name.self.json"
    "$bin/bvh-edit" -q "$out/$name.bvh" --fps 30 -o "$out/$name.30.bvh"
    "$bin/motion-eval" "$out/$name.30.bvh" > "$out/$name.m30.json"
    "$bin/motion-eval" --model "$model" --classify "$out/$name.bvh" > "$out/$name.classify.json"
  done
  for style in $(styles); do
    [ "$style" = normal ] && continue
    name="spec_$(basename "$spec" .json)_$style"
    "$bin/motion-eval" --model "$model" --classify "$out/spec_$(basename "$spec" .json)_normal.bvh" --posture "$style" > "$out/$name.posture.json"
  done
done
# The sources of the path specs: each style's held-out walks (at most four).
for style in $(styles); do
  n=0
  for f in "${heldout[@]}"; do
    case "$(basename "$f")" in *_walk_"$style"_* | *_walk-turn-*_"$style"_*) ;; *) continue ;; esac
    "$bin/motion-eval" "$f" > "$out/source_${style}_$n.json"
    n=$((n + 1))
    [ "$n" -ge 4 ] && break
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

# Classification and feet.
def top(p):
    return load(p)["takes"][0]
def val(j, key):
    # A dotted key reads into the per-foot-joint measures ("feet.left_toe.skate_weighted_cm_s").
    for part in key.split("."):
        j = j.get(part) if isinstance(j, dict) else None
    return j
def fmt(v, f="{:.1f}"):
    return "n/a" if v is None else f.format(v)
# Skate is judged per foot joint (each ankle and toe against the same joint of the sources),
# and a toe's speed jump against the sources' largest.
JOINTS = ("left_ankle", "left_toe", "right_ankle", "right_toe")
SHORT = dict(left_ankle="L ankle", left_toe="L toe", right_ankle="R ankle", right_toe="R toe")
keys = ([(f"feet.{j}.skate_weighted_cm_s", f"{SHORT[j]} skate weighted cm/s") for j in JOINTS] +
        [(f"feet.{j}.speed_jump_max_cm_s", f"{SHORT[j]} speed jump max cm/s") for j in ("left_toe", "right_toe")] +
        [("foot_speed_jump_max_cm_s", "foot speed jump max cm/s"), ("jerk_m_s3", "jerk m/s^3")])
is_skate = lambda k: k.endswith(".skate_weighted_cm_s")
is_jump = lambda k: "speed_jump" in k
def feet(take, sources, worse_source):
    # The reference of a skate key: the sources' mean (a named style's real walks) or the worse
    # source (a content clip and a path clip); of a jump, the sources' largest.
    t = load(take)
    src = [load(s) for s in sources]
    out = {}
    for k, _ in keys:
        v = val(t, k)
        s = [val(x, k) for x in src if val(x, k) is not None]
        ref = (max(s) if is_jump(k) or (worse_source and is_skate(k)) else statistics.mean(s)) if s else None
        out[k] = (v, ref)
    return out
def goal_met(k, v, ref):
    if v is None or ref is None:
        return None
    return v <= ref + 2 if is_skate(k) else v <= 1.3 * ref if k == "jerk_m_s3" else v <= ref
style_of = lambda f: os.path.basename(f).split("_")[2]
kind_of = lambda f: os.path.basename(f).split("_")[1].split("-")[0]
table = []
for rep in sorted(glob.glob(f"{out}/*__*.report.json")):
    n = rep[: -len(".report.json")]
    a, b = os.path.basename(n).split("__")
    c, pst = top(n + ".classify.json"), top(n + ".posture.json")
    table.append(dict(kind="pair", name=os.path.basename(n), style=style_of(a), content=kind_of(b), got=c["style"], got_content=c["content"],
                      p=c["style_probabilities"][style_of(a)], posture=pst["style"] == style_of(a),
                      feet=feet(n + ".m30.json", [n + ".srcA.json", n + ".srcB.json"], True)))
for rep in sorted(glob.glob(f"{out}/spec_*.report.json")):
    n = rep[: -len(".report.json")]
    spec, style = os.path.basename(n)[5:].rsplit("_", 1)
    if style == "normal":
        continue
    c, pst = top(n + ".classify.json"), top(n + ".posture.json")
    table.append(dict(kind="spec", name=f"{spec}, {style}", style=style, content="walk", got=c["style"], got_content=c["content"],
                      p=c["style_probabilities"][style], posture=pst["style"] == style,
                      feet=feet(n + ".m30.json", sorted(glob.glob(f"{out}/source_{style}_*.json")), False)))
print("\n| output | style (classified, p) | content (classified) | posture-only baseline | " + " | ".join(f"{h} (sources)" for _, h in keys) + " |")
print("|---|---|---|---|" + "---|" * len(keys))
for x in table:
    cells = [f"{fmt(v)} ({fmt(r)})" for k, _ in keys for v, r in [x["feet"][k]]]
    print(f"| {x['name']} | {x['style']} ({x['got']}, {x['p']:.2f}) | {x['content']} ({x['got_content']}) | {'fooled' if x['posture'] else 'not fooled'} | " + " | ".join(cells) + " |")
acc = lambda rows, f: 100 * sum(f(x) for x in rows) / max(1, len(rows))
for kind, label in (("spec", "named style x path spec"), ("pair", "content clip A along path B")):
    rows = [x for x in table if x["kind"] == kind]
    print(f"\n{label}: {len(rows)} outputs; style accuracy {acc(rows, lambda x: x['got'] == x['style']):.0f} % (goal >= 90), "
          f"content accuracy {acc(rows, lambda x: x['got_content'] == x['content']):.0f} %, "
          f"posture-only baseline style accuracy {acc(rows, lambda x: x['posture']):.0f} %")
    for k, h in keys:
        met = [goal_met(k, *x["feet"][k]) for x in rows]
        if any(m is None for m in met) or not met:
            print(f"  {h}: n/a")
        else:
            print(f"  {h}: goal met in {sum(met)}/{len(met)}")
    every = [all(goal_met(k, *x["feet"][k]) for k, _ in keys if is_skate(k)) for x in rows
             if all(goal_met(k, *x["feet"][k]) is not None for k, _ in keys if is_skate(k))]
    print(f"  skate, worst foot joint within its sources' + 2 cm/s: {sum(every)}/{len(every)}")
# Named like the Bandai takes (the labels style_of and kind_of read); the held-out CMU and m21
# takes are labelled otherwise.
held = [t for t in load(f"{out}/heldout.classify.json")["takes"] if os.path.basename(t["file"]).startswith("dataset-2_")]
print(f"\nclassifier on the {len(held)} held-out real takes: style accuracy {acc(held, lambda t: t['style'] == style_of(t['file'])):.0f} %, "
      f"content accuracy {acc(held, lambda t: t['content'] == kind_of(t['file'])):.0f} %")
print(f"model's own validation record: {json.dumps(load(f'{out}/model.json').get('classifier', {}))}")
PY
