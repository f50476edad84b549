#!/usr/bin/env bash
# The default model's validation takes: the takes of its own clip set (scripts/default-clips.sh)
# that its split held out, so never trained on. Writes motion-eval's report on them to JSON and
# prints their paths, one a line. The evaluation scripts start from it.
# Usage: scripts/validation-takes.sh MODEL JSON   (STRIDER_DATA, BUILD_DIR as elsewhere)
set -euo pipefail
cd "$(dirname "$0")/.."
model="$1" json="$2"
bin="${BUILD_DIR:-build}/apps"
clips="$(scripts/default-clips.sh)"
"$bin/motion-eval" --model "$model" --clips "$clips" > "$json"
python3 -c "import json, sys; print('\n'.join(json.load(open(sys.argv[1]))['files']))" "$json"
