#!/usr/bin/env bash
# Prepares (once) the clip set the default model is trained on, and prints its path: every
# shared data set, each take seen through its own skeleton's humanoid mapping: the Bandai
# locomotion takes, the CMU golden take, the Xia takes and the m21 takes (not m21's rest pose
# t.bvh, which holds no motion), with configs/default-model-prep.json (two copies of every take
# with varied bone lengths and joint places). The training configs and the evaluation scripts read it, so the
# model's validation takes are the same everywhere.
# Usage: scripts/default-clips.sh   (STRIDER_DATA, BUILD_DIR as elsewhere)
set -euo pipefail
cd "$(dirname "$0")/.."
data="${STRIDER_DATA:-../shared/data}"
bin="${BUILD_DIR:-build}/apps"
clips=runs/default.clips.bin
mkdir -p runs
if [ ! -f "$clips" ]; then
  mapfile -t m21 < <(ls "$data"/other-skeletons/m21/*.bvh | grep -v '/t\.bvh$')
  "$bin/motion-prep" -q --config configs/default-model-prep.json -o "$clips" "$data/bandai-locomotion" "$data/golden/cmu_131_01.bvh" \
    "$data/other-skeletons/xia" "${m21[@]}" --stats > runs/prep-stats.txt
fi
echo "$clips"
