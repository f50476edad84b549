#!/usr/bin/env bash
# Trains the default model on all shared data (scripts/model/default-clips.sh: Bandai locomotion,
# the CMU golden take, Xia and m21, mirrored, each through its own humanoid mapping), then the
# autoencoder and the regressor stages (configs/*.json), resuming whatever a previous run of this
# script left in runs/. Writes samples/models/bandai-locomotion.ckpt and its loss CSVs.
# Needs the build and the shared data; about 30-40 minutes on 2 cores. Run it in the background:
# nohup scripts/model/train-default-model.sh > runs/train.log 2>&1 &
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
mkdir -p runs samples/models
scripts/model/default-clips.sh > /dev/null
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
