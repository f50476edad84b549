#!/usr/bin/env bash
# The default model's validation takes: the takes of its own clip set
# (scripts/model/default-clips.sh) that its split held out, so never trained on. Writes
# motion-eval's report on them to JSON and prints their paths, one a line; fails (exit 1, one line
# on stderr) when there are none. The evaluation scripts start from it:
# list="$(scripts/model/validation-takes.sh M J)" stops a script under set -e where a process
# substitution would not. MODEL and JSON are relative to the repository root. Needs motion-eval and
# the default clip set (made here if missing, a few minutes); then seconds.
# Usage: scripts/model/validation-takes.sh MODEL JSON  (STRIDER_DATA, BUILD_DIR: scripts/lib.sh)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
model="$1" json="$2"
clips="$(scripts/model/default-clips.sh)"
"$bin/motion-eval" --model "$model" --clips "$clips" > "$json"
python3 - "$json" "$model" << 'PY'
import json, sys
files = json.load(open(sys.argv[1]))["files"]
if not files:
    sys.exit(f"validation-takes: {sys.argv[2]} has no validation takes")
print("\n".join(files))
PY
