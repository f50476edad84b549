#!/usr/bin/env bash
# Prepares (once) the clip set the default model is trained on, and prints its path: every
# shared data set, each take seen through its own skeleton's humanoid mapping: the Bandai
# locomotion takes, the CMU golden take, the Xia takes and the m21 takes (not m21's rest pose
# t.bvh, which holds no motion), with configs/default-model-prep.json (three varied copies of
# every take; made again when that file changes). The training configs and the evaluation
# scripts read it, so the model's validation takes are the same everywhere. Needs motion-prep
# and the shared data; a few minutes the first time, then nothing to do.
# Usage: scripts/model/default-clips.sh   (STRIDER_DATA, BUILD_DIR as in scripts/lib.sh)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
clips=runs/default.clips.bin
stamp=runs/default.clips.prep.json # the preparation the clip set was made with
mkdir -p runs
# A clip set made with other settings than configs/default-model-prep.json's is made again.
[ -f "$clips" ] && ! cmp -s configs/default-model-prep.json "$stamp" && rm -f "$clips"
if [ ! -f "$clips" ]; then
  mapfile -t m21 < <(ls "$data"/other-skeletons/m21/*.bvh | grep -v '/t\.bvh$')
  "$bin/motion-prep" -q --config configs/default-model-prep.json -o "$clips" "$data/bandai-locomotion" "$data/golden/cmu_131_01.bvh" \
    "$data/other-skeletons/xia" "${m21[@]}" --stats > runs/prep-stats.txt
  cp configs/default-model-prep.json "$stamp"
fi
echo "$clips"
