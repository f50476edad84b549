#!/usr/bin/env bash
# Refits in samples/models/bandai-locomotion.ckpt what this build's finish step computes from the
# training data (the style bank per style and content kind, the per-style gait, the classifier)
# without retraining its networks (motion-train --refit: motion-eval --model ... --clips ...
# gives the same MPJPE before and after). For a clip set of the same takes with new labels.
# Needs the build and the shared data; a few minutes (the clip set's preparation, if
# scripts/model/default-clips.sh has not made it yet, then the finish step, under a minute).
# Usage: scripts/model/refresh-default-model.sh
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
mkdir -p runs
# The clip set the default model was trained on (configs/regressor.json reads it).
clips="$(scripts/model/default-clips.sh)"
# The finished model is its own autoencoder input (resuming reads the frozen networks from it).
cp samples/models/bandai-locomotion.ckpt runs/refresh-input.ckpt
cp samples/models/bandai-locomotion.ckpt runs/refresh.ckpt
python3 - <<'PY'
import json
c = json.load(open("configs/regressor.json"))
c.update(autoencoder="runs/refresh-input.ckpt", output="runs/refresh.ckpt")
json.dump(c, open("runs/refresh.json", "w"), indent=2)
PY
"$bin/motion-train" --config runs/refresh.json --refit
cp runs/refresh.ckpt samples/models/bandai-locomotion.ckpt
rm -f runs/refresh-input.ckpt runs/refresh.ckpt runs/refresh.ckpt.csv runs/refresh.json
echo "refreshed samples/models/bandai-locomotion.ckpt"
