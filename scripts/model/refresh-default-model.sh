#!/usr/bin/env bash
# Refits in samples/models/bandai-locomotion.ckpt what this build's finish step computes from the
# training data (the style bank per style and content kind, the per-style gait, the classifier)
# without retraining its networks (motion-train --refit: motion-eval --model ... --clips ...
# gives the same MPJPE before and after). For a clip set of the same takes with new labels.
# Usage: scripts/refresh-default-model.sh
set -euo pipefail
cd "$(dirname "$0")/.."
data="${STRIDER_DATA:-../shared/data}"
bin="${BUILD_DIR:-build}/apps"
mkdir -p runs
# The clip set the default model was trained on (configs/regressor.json reads it).
clips="$(scripts/default-clips.sh)"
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
