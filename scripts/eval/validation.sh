#!/usr/bin/env bash
# The manifold and the regressor on the default model's own validation takes (the takes of
# runs/default.clips.bin its split held out), as they are: each take prepared again with
# configs/prep.json (no varied copies), then motion-eval --model MODEL --clips C --all on all of
# them and on each data family among them. MPJPE in cm of root-local joint positions.
# Prints one line per set; JSON under runs/eval-validation/ (OUT overrides).
# Needs the build and the shared data; a few minutes (the default clip set first, if missing).
# Usage: [MODEL=M] scripts/eval/validation.sh   (STRIDER_DATA, BUILD_DIR as in scripts/lib.sh)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
out="${OUT:-runs/eval-validation}"
mkdir -p "$out"
listed="$(scripts/model/validation-takes.sh "$model" "$out/model.json")"
mapfile -t files <<< "$listed"
# The family of a take by its directory, as scripts/model/default-clips.sh gathers them.
family() {
  case "$1" in
    */bandai-locomotion/*) echo bandai ;;
    */other-skeletons/xia/*) echo xia ;;
    */other-skeletons/m21/*) echo m21 ;;
    */cmu_*) echo cmu ;;
    *) echo other ;;
  esac
}
declare -A members
for f in "${files[@]}"; do
  fam="$(family "$f")"
  members[$fam]+="$f"$'\n'
done
measure() {  # NAME FILE...
  local name="$1"
  shift
  "$bin/motion-prep" -q --config configs/prep.json -o "$out/$name.clips.bin" "$@" > /dev/null
  "$bin/motion-eval" --model "$model" --clips "$out/$name.clips.bin" --all > "$out/$name.json"
  python3 - "$out/$name.json" "$name" "$#" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
n = int(sys.argv[3])
print(f"{sys.argv[2]}: {n} take{'s' if n != 1 else ''}, {d['windows']} windows; autoencoder "
      f"{d['autoencoder_mpjpe_cm']:.2f} cm, regressor {d['regressor_mpjpe_cm']:.2f}, "
      f"mean pose {d['mean_pose_mpjpe_cm']:.2f}")
EOF
}
measure all "${files[@]}"
for fam in bandai cmu m21 xia other; do
  [ -n "${members[$fam]:-}" ] || continue
  mapfile -t sel < <(printf '%s' "${members[$fam]}")
  measure "$fam" "${sel[@]}"
done
