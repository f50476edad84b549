#!/usr/bin/env bash
# Data-parallel training over MPI on this machine: autoencoder and regressor training
# throughput (steps/s and windows/s, the median over every epoch of every repeat) with
# 1 rank × 2 threads (no mpirun), 2 ranks × 1 thread and 2 ranks × 2 threads (oversubscribed on
# 2 cores, for the record), and the median time of one MPI_Allreduce of the real gradient size
# (autoencoder + regressor: 1.65 M floats, 6.6 MB) on 2 ranks. Prints a JSON summary last, with
# the load average before and after (the cores may be shared: run it when the load is lowest).
# Needs a build with STRIDER_MPI (OpenMPI's mpirun) and the shared data; about 15 minutes with
# the defaults.
# usage: scripts/bench/mpi.sh   (env: BUILD_DIR=build, STRIDER_DATA=../shared/data, TAKES=48
#        Bandai takes, EPOCHS=2 per run, REPEATS=3 runs per layout, BATCH=32)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
takes_dir="$data/bandai-locomotion"
takes="${TAKES:-48}"
epochs="${EPOCHS:-2}"
repeats="${REPEATS:-3}"
batch="${BATCH:-32}"
for tool in motion-prep motion-train motion-bench; do
  [ -x "$bin/$tool" ] || { echo "error: $bin/$tool missing: build first" >&2; exit 1; }
done
command -v mpirun >/dev/null || { echo "error: mpirun missing (scripts/dev/setup.sh installs openmpi-bin)" >&2; exit 1; }
[ -d "$takes_dir" ] || { echo "error: $takes_dir not found (set STRIDER_DATA)" >&2; exit 1; }
# OpenMPI refuses root unless told; CI and containers run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe --bind-to none -np 2)

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
mapfile -t files < <(find "$takes_dir" -name '*.bvh' | sort | head -n "$takes")
"$bin/motion-prep" -q -o "$out/clips.bin" "${files[@]}"

config() {  # STAGE THREADS OUTPUT
  local ae=""
  [ "$1" = regressor ] && ae="$out/ae.ckpt"
  printf '{"stage": "%s", "data": "%s", "output": "%s", "autoencoder": "%s", "epochs": %d, "batch": %d, "threads": %d, "validation_share": 0}\n' \
    "$1" "$out/clips.bin" "$3" "$ae" "$epochs" "$batch" "$2"
}
run() {  # STAGE RANKS THREADS REPEAT
  local name="$1-$2x$3-$4"
  config "$1" "$3" "$out/$name.ckpt" > "$out/$name.json"
  local launch=()
  [ "$2" -gt 1 ] && launch=("${mpirun[@]}")
  echo "$1: $2 rank(s) × $3 thread(s), run $4 ..." >&2
  "${launch[@]}" "$bin/motion-train" -q --config "$out/$name.json" --report "$out/$name.report.json"
}
# The autoencoder the regressor stage trains through.
config autoencoder 2 "$out/ae.ckpt" > "$out/ae.json"
"$bin/motion-train" -q --config "$out/ae.json"
for stage in autoencoder regressor; do
  for r in $(seq "$repeats"); do
    run "$stage" 1 2 "$r"
    run "$stage" 2 1 "$r"
    run "$stage" 2 2 "$r"
  done
done
"${mpirun[@]}" "$bin/motion-bench" allreduce --floats 1650000 --repeats 100 > "$out/allreduce.json"
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"

/usr/bin/env python3 - "$out" "$batch" "$load_before" "$load_after" <<'PY'
import glob, json, statistics, sys
out, batch, before, after = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
result = {"load_average_before": before, "load_average_after": after, "batch": batch, "stages": {}}
for stage in ("autoencoder", "regressor"):
    rows = {}
    for layout in ("1x2", "2x1", "2x2"):
        epochs = []
        for path in sorted(glob.glob(f"{out}/{stage}-{layout}-*.report.json")):
            epochs += json.load(open(path))["epochs"]
        steps_s = statistics.median(e["steps"] / e["seconds"] for e in epochs)
        allreduce = statistics.median(e["allreduce_ms_per_step"] for e in epochs)
        rows[layout] = {"steps_per_s": round(steps_s, 3), "windows_per_s": round(steps_s * batch, 1),
                        "step_ms": round(1000 / steps_s, 1),
                        "allreduce_ms_per_step_in_training": round(allreduce, 2),
                        "epochs_measured": len(epochs)}
    rows["2x1_over_1x2"] = round(rows["2x1"]["steps_per_s"] / rows["1x2"]["steps_per_s"], 3)
    result["stages"][stage] = rows
result["allreduce_2_ranks"] = json.load(open(f"{out}/allreduce.json"))
print(json.dumps(result, indent=2))
for stage, rows in result["stages"].items():
    print(f"{stage:12s} " + "  ".join(f"{k} {v['step_ms']:.0f} ms/step" for k, v in rows.items()
                                       if isinstance(v, dict)) +
          f"  2x1/1x2 = {rows['2x1_over_1x2']:.3f}", file=sys.stderr)
PY
