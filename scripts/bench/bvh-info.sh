#!/usr/bin/env bash
# bvh-info end to end (read, parse, summarise, print) over every take of bandai-locomotion in one
# process, against the in-memory std::from_chars scan of the same bytes that `motion-bench bvh`
# measures on one thread. Prints the throughputs and their ratio (medians of 5 runs) for
# bvh-info on its default threads (one file per thread) and on one thread. The baseline runs
# with OMP_NUM_THREADS=1: otherwise the idle OpenMP workers of the benchmark's earlier parallel
# parts spin beside it on a 2-core machine and halve it.
#
# Needs bvh-info and motion-bench built, and the shared data; about ten seconds.
#
# usage: scripts/bench/bvh-info.sh [BUILD_DIR] [DATA_DIR]   (default: $BUILD_DIR and
#        $STRIDER_DATA as in scripts/lib.sh; paths given here are relative to where it is run)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
build="$BUILD_DIR"
[ $# -ge 1 ] && build="$(caller_path "$1")"
[ $# -ge 2 ] && data="$(caller_path "$2")"
dir=$data/bandai-locomotion
[ -d "$dir" ] || { echo "error: no $dir" >&2; exit 1; }
baseline=$(OMP_NUM_THREADS=1 "$build/apps/motion-bench" bvh --data "$data" --repeats 5 --json |
  python3 -c 'import json,sys; c=json.load(sys.stdin)["bandai_locomotion"]; print(c["megabytes"], c["from_chars_baseline_mb_s"])')
set -- $baseline
megabytes=$1 from_chars=$2
run() {  # run LABEL [ENV...]: bvh-info's median over 5 runs against the baseline
  label=$1
  shift
  times=""
  for i in 1 2 3 4 5; do
    start=$(date +%s.%N)
    env "$@" "$build/apps/bvh-info" "$dir"/*.bvh >/dev/null
    times="$times $(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN { print a - b }')"
  done
  median=$(echo $times | tr ' ' '\n' | sort -g | sed -n 3p)
  python3 -c "
mb, base, s = $megabytes, $from_chars, $median
print(f'bvh-info ($label): {mb:.1f} MB in {s:.3f} s = {mb / s:.1f} MB/s; from_chars baseline (1 thread) {base:.1f} MB/s; ratio {mb / s / base:.2f}')"
}
run "default threads"
run "1 thread" OMP_NUM_THREADS=1
