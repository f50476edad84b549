#!/usr/bin/env bash
# Runs the PyTorch peer (../shared/bench/torch_peer.py, Debian python3-torch) and
# `motion-bench nn` with the same shapes and thread count, one after the other in this run, and
# prints our time / PyTorch's time for each measurement.
# Needs motion-bench built and Debian's python3-torch; a minute or two.
# usage: scripts/bench/peer.sh [THREADS] [STYLE_ITERS]   (BUILD_DIR, STRIDER_SHARED override)
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
threads="${1:-2}"
iters="${2:-250}"
shared="${STRIDER_SHARED:-../shared}"
peer="$shared/bench/torch_peer.py"
[ -f "$peer" ] || { echo "error: $peer not found (set STRIDER_SHARED)" >&2; exit 1; }
/usr/bin/python3 -c "import torch" 2>/dev/null || {
  echo "error: PyTorch missing; install Debian's python3-torch (apt-get install python3-torch)" >&2; exit 1; }
[ -x "$bin/motion-bench" ] || { echo "error: build first (scripts/dev/build.sh)" >&2; exit 1; }

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "PyTorch peer, $threads threads ..." >&2
/usr/bin/python3 "$peer" --threads "$threads" --iters "$iters" > "$out/peer.json"
echo "strider, $threads threads ..." >&2
"$bin/motion-bench" nn --json --threads "$threads" --iters "$iters" > "$out/ours.json"
/usr/bin/python3 - "$out/peer.json" "$out/ours.json" <<'PY'
import json, sys
peer = json.load(open(sys.argv[1]))
ours = json.load(open(sys.argv[2]))
goals = {"ae_train_step_ms": 0.75, "reg_train_step_ms": 0.75, "content_from_path_ms": 0.15,
         "ae_roundtrip_ms": 0.15, "style_transfer_ms": 0.10}
print(f"{'measurement':24} {'PyTorch ms':>12} {'strider ms':>12} {'ratio':>7} {'goal':>6}")
for key, goal in goals.items():
    ratio = ours[key] / peer[key]
    print(f"{key:24} {peer[key]:12.1f} {ours[key]:12.1f} {ratio:7.3f} {'<=' + str(goal):>6} {'ok' if ratio <= goal else 'MISSED'}")
print(f"threads {ours['threads']}, batch {ours['batch']}, style iterations {ours['style_iters']}")
print(f"Eigen sgemm roofline {ours['gemm_gflops']:.1f} GFLOP/s; AE step {ours['ae_train_step_gflop']:.1f} GFLOP at "
      f"{ours['ae_train_gflops']:.1f} GFLOP/s ({100 * ours['ae_train_roofline_share']:.0f} %), regressor step "
      f"{ours['reg_train_step_gflop']:.1f} GFLOP at {ours['reg_train_gflops']:.1f} GFLOP/s "
      f"({100 * ours['reg_train_roofline_share']:.0f} %)")
PY
