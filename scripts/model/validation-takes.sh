#!/usr/bin/env bash
# The default model's validation takes: the takes of its own clip set (scripts/default-clips.sh)
# that its split held out, so never trained on. Writes motion-eval's report on them to JSON and
# prints their paths, one a line; fails (exit 1, one line on stderr) when there are none. The
# evaluation scripts start from it: list="$(scripts/validation-takes.sh M J)" stops a script
# under set -e where a process substitution would not.
# Usage: scripts/validation-takes.sh MODEL JSON   (STRIDER_DATA, BUILD_DIR as elsewhere)
set -euo pipefail
cd "$(dirname "$0")/.."
model="$1" json="$2"
bin="${BUILD_DIR:-build}/apps"
clips="$(scripts/default-clips.sh)"
"$bin/motion-eval" --model "$model" --clips "$clips" > "$json"
python3 - "$json" "$model" << 'PY'
import json, sys
files = json.load(open(sys.argv[1]))["files"]
if not files:
    sys.exit(f"validation-takes: {sys.argv[2]} has no validation takes")
print("\n".join(files))
PY
