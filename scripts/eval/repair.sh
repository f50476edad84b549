#!/usr/bin/env bash
# The repair benchmark: takes the default model never trained on, per data family,
# corrupted by `bvh-edit --corrupt SEED` (Gaussian noise of 3 degrees on every non-root rotation
# channel of every frame, and in 2 % of the frames one random non-root joint +-30 degrees on each
# of its rotation channels; the seed is the take's number in its family), repaired with
# configs/repair.json by --method robust and by --method projection, and measured against the
# clean take with motion-eval. The clean take is repaired too (a repair should not harm it).
#
# Families: bandai (the default model's validation takes), xia, m21 (other-skeletons/), cmu (the
# golden CMU take), and variants of the first Bandai validation take made with bvh-edit (mm:
# --units mm; zup: --up z; renamed: every joint renamed). A family the model refuses ("fits no
# skeleton profile") is printed as a refused row.
#
# Prints the per-take table, then one row per family and method: the MPJPE ratio repaired /
# corrupted (goal <= 0.50), the clean take's change (cm, goal <= 1.0), the bone-direction p99
# against the clean take (degrees, goal <= 10) and the height-weighted foot skate repaired minus
# clean of the worst foot joint (each ankle and toe against the same joint of the clean take;
# cm/s, goal <= +2), each as mean and worst take. Per-take files lie under
# runs/eval-repair/FAMILY/.
# Needs the build and the shared data; a few minutes with the defaults, an hour or more with
# every take (MAX_TAKES_PER_FAMILY 0).
# Usage: [REPAIR_CONFIG=F] [OUT=DIR] [METHODS=M] scripts/eval/repair.sh [MAX_TAKES_PER_FAMILY [FAMILIES]]
#   MAX_TAKES_PER_FAMILY  default 3 (spread evenly over the family); 0 takes every take
#   FAMILIES              comma-separated, default bandai,xia,m21,cmu,mm,zup,renamed
#   REPAIR_CONFIG         repair settings (default configs/repair.json), to try others
#   OUT                   where the per-take files go (default runs/eval-repair)
#   METHODS               the methods to run (default "robust projection")
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
max="${1:-3}"
families="${2:-bandai,xia,m21,cmu,mm,zup,renamed}"
out="${OUT:-runs/eval-repair}"
config="${REPAIR_CONFIG:-configs/repair.json}"
mkdir -p "$out"
listed="$(scripts/model/validation-takes.sh "$model" "$out/model.json")"
mapfile -t validation <<< "$listed"

# Runs a command; on failure writes its first error line to the file $1 and returns 1.
attempt() {
  local why="$1"
  shift
  if ! "$@" 2> "$why.err"; then
    head -n 1 "$why.err" > "$why"
    return 1
  fi
}

# The takes of a family, one path a line (variants are written under $out/FAMILY/source/).
takes_of() {
  case "$1" in
    bandai) printf '%s\n' "${validation[@]}" ;;
    xia) ls "$data"/other-skeletons/xia/*.bvh ;;
    m21) ls "$data"/other-skeletons/m21/*.bvh | grep -v '/t\.bvh$' ;; # t.bvh: a T-pose
    cmu) ls "$data"/golden/cmu_*.bvh ;;
    mm | zup | renamed)
      local dir="$out/$1/source" first="${validation[0]}"
      mkdir -p "$dir"
      local made
      made="$dir/$(basename "$first")"
      case "$1" in
        mm) attempt "$out/$1/refused" "$bin/bvh-edit" "$first" --units mm -o "$made" --force || return 0 ;;
        zup) attempt "$out/$1/refused" "$bin/bvh-edit" "$first" --up z -o "$made" --force || return 0 ;;
        renamed) sed -E 's/^([[:space:]]*(ROOT|JOINT)[[:space:]]+)(.*)$/\1take_\3/' "$first" > "$made" ;;
      esac
      echo "$made"
      ;;
    *)
      echo "eval/repair.sh: unknown family '$1'" >&2
      exit 2
      ;;
  esac
}

IFS=, read -ra wanted <<< "$families"
for family in "${wanted[@]}"; do
  dir="$out/$family"
  mkdir -p "$dir"
  rm -f "$dir"/*.json "$dir"/*.bvh "$dir"/refused "$dir"/refused.err
  # At most MAX takes, spread evenly over the family's list (walks and runs alike).
  mapfile -t takes < <(takes_of "$family" | python3 -c "
import sys
t = [l.strip() for l in sys.stdin if l.strip()]
m = $max if 0 < $max < len(t) else len(t)
print('\n'.join(t[i * len(t) // m] for i in range(m)))")
  n=0
  for take in "${takes[@]}"; do
    [ -n "$take" ] || continue
    n=$((n + 1))
    name=$(basename "$take" .bvh)
    w="$dir/$name"
    "$bin/bvh-edit" "$take" --corrupt "$n" -o "$w.corrupted.bvh" --force
    "$bin/motion-eval" "$w.corrupted.bvh" --reference "$take" > "$w.corrupted.eval.json" 2> /dev/null ||
      rm -f "$w.corrupted.eval.json"
    for method in ${METHODS:-robust projection}; do
      for input in repaired clean; do
        src="$w.corrupted.bvh"
        [ "$input" = clean ] && src="$take"
        r="$w.$method.$input"
        if attempt "$dir/refused" "$bin/motion-repair" -q --model "$model" --config "$config" --method "$method" \
          "$src" -o "$r.bvh" --report "$r.report.json" --force; then
          "$bin/motion-eval" "$r.bvh" --reference "$take" > "$r.eval.json"
        fi
      done
    done
    [ -f "$dir/refused" ] && break # the model refuses this family: one try is enough
  done
done

python3 - "$out" "$families" << 'PY'
import glob, json, os, statistics, sys
out, families = sys.argv[1], sys.argv[2].split(",")
load = lambda p: json.load(open(p)) if os.path.exists(p) else None
JOINTS = ("left_ankle", "left_toe", "right_ankle", "right_toe")
# The skate goal holds per foot joint: each joint's weighted skate against the same joint's in
# the clean take; a take is judged by its worst joint.
excess = lambda x: max(a - b for a, b in x["feet"].values())
worst_joint = lambda x: max(x["feet"], key=lambda j: x["feet"][j][0] - x["feet"][j][1])
rows, summary = [], []
for family in families:
    d = f"{out}/{family}"
    refused = open(f"{d}/refused").read().strip() if os.path.exists(f"{d}/refused") else None
    names = sorted({os.path.basename(p)[: -len(".corrupted.bvh")] for p in glob.glob(f"{d}/*.corrupted.bvh")})
    per = {"robust": [], "projection": []}
    for name in names:
        c = load(f"{d}/{name}.corrupted.eval.json")
        for method in per:
            r = load(f"{d}/{name}.{method}.repaired.eval.json")
            k = load(f"{d}/{name}.{method}.clean.eval.json")
            if not (c and r and k):
                continue
            x = dict(family=family, name=name, method=method, corrupt=c["mpjpe_cm"],
                     repaired=r["mpjpe_cm"], ratio=r["mpjpe_cm"] / c["mpjpe_cm"],
                     clean=k["mpjpe_cm"], p99=r["bone_direction_p99_deg"],
                     p99_corrupt=c["bone_direction_p99_deg"],
                     feet={j: (r["take"]["feet"][j]["skate_weighted_cm_s"],
                               r["reference"]["feet"][j]["skate_weighted_cm_s"]) for j in JOINTS},
                     jump=r["take"]["foot_speed_jump_max_cm_s"],
                     clean_jump=r["reference"]["foot_speed_jump_max_cm_s"])
            per[method].append(x)
            rows.append(x)
    summary.append((family, refused, per))

print("| family | take | method | MPJPE corrupted (cm) | repaired (cm) | ratio | clean take's change (cm) | bone dir. p99 corrupted / repaired (deg) | weighted skate repaired / clean, cm/s: L ankle, L toe, R ankle, R toe | worst joint - clean (cm/s) | foot speed jump repaired / clean (cm/s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for x in rows:
    feet = ", ".join(f"{a:.1f} / {b:.1f}" for a, b in (x["feet"][j] for j in JOINTS))
    print(f"| {x['family']} | {x['name']} | {x['method']} | {x['corrupt']:.2f} | {x['repaired']:.2f} | {x['ratio']:.2f} | "
          f"{x['clean']:.2f} | {x['p99_corrupt']:.1f} / {x['p99']:.1f} | {feet} | {excess(x):+.1f} ({worst_joint(x)}) | "
          f"{x['jump']:.0f} / {x['clean_jump']:.0f} |")
print()
print("| family | method | takes | MPJPE ratio: mean, worst (goal <= 0.50) | clean change cm: mean, worst (goal <= 1.0) | bone dir. p99 deg: mean, worst (goal <= 10) | worst foot joint's weighted skate - clean cm/s: mean, worst (goal <= +2) | at goal |")
print("|---|---|---|---|---|---|---|---|")
for family, refused, per in summary:
    if refused or not any(per.values()):  # METHODS may name projection alone
        print(f"| {family} | refused | 0 | {refused or 'no takes'} | | | | |")
        continue
    for method, xs in per.items():
        if not xs:
            continue
        mean = lambda k: statistics.mean(v[k] for v in xs)
        worst = lambda k: max(v[k] for v in xs)
        skate = [excess(v) for v in xs]
        ok = worst("ratio") <= 0.5 and worst("clean") <= 1.0 and worst("p99") <= 10 and max(skate) <= 2
        print(f"| {family} | {method} | {len(xs)} | {mean('ratio'):.2f}, {worst('ratio'):.2f} | {mean('clean'):.2f}, {worst('clean'):.2f} | "
              f"{mean('p99'):.1f}, {worst('p99'):.1f} | {statistics.mean(skate):+.1f}, {max(skate):+.1f} | {'yes' if ok else 'no'} |")
PY
