#!/usr/bin/env bash
# Trains the default model on all shared data (scripts/default-clips.sh: Bandai locomotion, the
# CMU golden take, Xia and m21, mirrored, each through its own humanoid mapping), then the
# autoencoder and the regressor stages (configs/*.json), resuming whatever a previous run of
# this script left in runs/. Writes samples/models/bandai-locomotion.ckpt and its loss CSVs.
# Run it in the background: nohup scripts/train-default-model.sh > runs/train.log 2>&1 &
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/apps"
mkdir -p runs samples/models
scripts/default-clips.sh > /dev/null
start=$(date +%s)
for stage in autoencoder regressor; do
  ckpt="runs/$stage.ckpt"
  [ "$stage" = regressor ] && ckpt=runs/model.ckpt
  if [ -f "$ckpt" ]; then
    "$bin/motion-train" --config "configs/$stage.json" --resume
  else
    "$bin/motion-train" --config "configs/$stage.json"
  fi
done
cp runs/model.ckpt samples/models/bandai-locomotion.ckpt
cp runs/autoencoder.ckpt.csv samples/models/bandai-locomotion.autoencoder-loss.csv
cp runs/model.ckpt.csv samples/models/bandai-locomotion.regressor-loss.csv
echo "wrote samples/models/bandai-locomotion.ckpt in $(( $(date +%s) - start )) s"
