#!/bin/bash
# The hostile-use table: runs every row of cases.txt for one tool (or all with "all") and checks
# each for its exit code, its message, that its scratch directory holds afterwards exactly the
# files it was seeded with, unchanged (no output, no temporary file, no input destroyed), and that
# it ends within its time and memory bounds.
#
# usage: run.sh TOOL|all BIN_DIR SOURCE_DIR DATA_DIR WORK_DIR
#
# A row of cases.txt: TOOL | SETUP | ARGUMENTS | EXIT | REGEX, fields separated by " | ". SETUP
# (shell, may be empty) runs in the case's empty scratch directory and seeds it; ARGUMENTS is a
# shell word list (redirections allowed) evaluated there; REGEX (grep -E) must match the merged
# stdout and stderr. Variables: $GEN (generated damaged inputs), $DATA (shared data), $SRC
# (source tree), $T (a golden take), $M (the committed model).
set -u
tool=$1
mkdir -p "$5"
BIN=$(cd "$2" && pwd) SRC=$(cd "$3" && pwd) DATA=$(cd "$4" 2>/dev/null && pwd) WORK=$(cd "$5" && pwd)
TIME_LIMIT=${HOSTILE_TIME_LIMIT:-60}
MEMORY_KB=${HOSTILE_MEMORY_KB:-3000000}
GEN=$WORK/gen
T=$DATA/golden/dataset-2_walk_normal_013.bvh
M=$SRC/samples/models/bandai-locomotion.ckpt
OUT=$WORK/out
export GEN DATA SRC T M OUT STRIDER_DATA=$DATA
if [ ! -f "$T" ]; then
  echo "skipped: no shared data at $DATA"
  exit 0
fi
mkdir -p "$WORK" "$OUT"
# The damaged inputs, made once per tool run (a clip set from one golden take, then copies of it
# and of the model with one defect each), and again when gen.py changes.
mkdir -p "$GEN.$tool"
GEN=$GEN.$tool
made_by=$(md5sum < "$SRC/tests/hostile/gen.py")
if [ "$(cat "$GEN/done" 2>/dev/null)" != "$made_by" ]; then
  "$BIN/motion-prep" -q -o "$GEN/clips.bin" "$T" "$DATA/golden/dataset-2_run_normal_001.bvh" ||
    exit 1
  python3 "$SRC/tests/hostile/gen.py" "$GEN" "$M" "$GEN/clips.bin" || exit 1
  echo "$made_by" > "$GEN/done"
fi
export GEN
snapshot() { (cd "$1" && find . -mindepth 1 -printf '%p %s\n' | sort && find . -type f -exec md5sum {} + | sort -k2); }
passed=0 failed=0 n=0
while IFS= read -r line; do
  case "$line" in '#'* | '') continue ;; esac
  IFS='|' read -r t setup args code regex <<<"$line"
  t=$(echo $t)
  [ "$tool" = all ] || [ "$t" = "$tool" ] || continue
  setup=${setup# }; setup=${setup% }; args=${args# }; args=${args% }
  code=$(echo $code); regex=${regex# }
  n=$((n + 1))
  S=$WORK/case-$t-$n
  rm -rf "$S" && mkdir -p "$S"
  (cd "$S" && eval "$setup") >/dev/null 2>&1
  before=$(snapshot "$S")
  start=$(date +%s.%N)
  out=$(cd "$S" && ulimit -v "$MEMORY_KB" && eval "timeout -k 5 $TIME_LIMIT $BIN/$t $args" 2>&1)
  rc=$?
  seconds=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN { print a - b }')
  after=$(snapshot "$S")
  problems=""
  [ "$rc" = "$code" ] || problems+=" exit $rc (expected $code)"
  echo "$out" | grep -Eq -- "$regex" || problems+=" message does not match /$regex/"
  [ "$before" = "$after" ] || problems+=" scratch changed: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | tr '\n' ' ')"
  if [ -n "$problems" ]; then
    failed=$((failed + 1))
    printf 'FAIL %s %s:%s\n  output: %s\n' "$t" "$args" "$problems" "$(echo "$out" | head -5)"
  else
    passed=$((passed + 1))
    printf 'ok   %-13s %5.1fs  %s\n' "$t" "$seconds" "$args"
    rm -rf "$S"
  fi
done <"$SRC/tests/hostile/cases.txt"
echo "$tool: $passed passed, $failed failed of $n"
[ "$failed" = 0 ] && [ "$n" -gt 0 ]
