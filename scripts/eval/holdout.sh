#!/usr/bin/env bash
# The manifold on performers it has never seen: held out by data set, not by take. Trains the
# autoencoder stage (configs/autoencoder.json, output and data redirected) on every shared data set
# but the held-out ones, then measures its MPJPE (cm, root-local joint positions, the same measure
# as motion-eval --model) on every window of the held-out sets, and the committed default model's on
# the same windows (it trained on them) for comparison. Resumes a run that was stopped. Results:
# runs/holdout-NAME/result.json (also each held-out set alone) and one line on stdout.
# Needs the build and the shared data; trains an autoencoder, so about 15-30 minutes on 2 cores.
# Usage: [PREP_CONFIG=F] [AUTOENCODER_CONFIG=F] [EPOCHS=N] [TAG=T] scripts/eval/holdout.sh [SETS]
#   SETS         comma-separated, of xia, m21, cmu (default xia,m21: m21's style clips are partly
#                derived from Xia's performers, so holding out one alone would leak the other)
#   PREP_CONFIG  prep settings of the training takes (default configs/default-model-prep.json,
#                the default model's; the held-out takes are always prepared with
#                configs/prep.json, without varied copies)
#   AUTOENCODER_CONFIG  the autoencoder's training settings (default configs/autoencoder.json;
#                its data and output are redirected)
#   EPOCHS       autoencoder epochs (default the autoencoder config's)
#   TAG          suffix of the run's directory, runs/holdout-SETS-TAG
# Run it in the background: nohup scripts/eval/holdout.sh > runs/holdout.log 2>&1 &
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
sets="${1:-xia,m21}"
prep="${PREP_CONFIG:-configs/default-model-prep.json}"
dir="runs/holdout-${sets//,/-}${TAG:+-$TAG}"
mkdir -p "$dir"
takes_of() {
  case "$1" in
    bandai) ls "$data"/bandai-locomotion/*.bvh ;;
    cmu) echo "$data/golden/cmu_131_01.bvh" ;;
    xia) ls "$data"/other-skeletons/xia/*.bvh ;;
    m21) ls "$data"/other-skeletons/m21/*.bvh | grep -v '/t\.bvh$' ;; # t.bvh: a T-pose
    *)
      echo "eval/holdout.sh: unknown data set '$1' (xia, m21, cmu)" >&2
      exit 2
      ;;
  esac
}
IFS=, read -ra held <<< "$sets"
train=() test=()
for s in bandai cmu xia m21; do
  mapfile -t t < <(takes_of "$s")
  if printf '%s\n' "${held[@]}" | grep -qx "$s"; then test+=("${t[@]}"); else train+=("${t[@]}"); fi
done
[ ${#test[@]} -gt 0 ] || { echo "eval/holdout.sh: nothing held out" >&2; exit 2; }
[ -f "$dir/train.clips.bin" ] || "$bin/motion-prep" -q --config "$prep" -o "$dir/train.clips.bin" "${train[@]}"
[ -f "$dir/test.clips.bin" ] || "$bin/motion-prep" -q -o "$dir/test.clips.bin" "${test[@]}"
python3 - "$dir" "${EPOCHS:-}" "${AUTOENCODER_CONFIG:-configs/autoencoder.json}" << 'PY'
import json, sys
d, epochs, config = sys.argv[1:]
c = json.load(open(config))
c.update(data=f"{d}/train.clips.bin", output=f"{d}/autoencoder.ckpt")
if epochs:
    c["epochs"] = int(epochs)
c["comment"] = f"{config} with the held-out data sets left out (scripts/eval/holdout.sh)"
json.dump(c, open(f"{d}/autoencoder.json", "w"), indent=2)
PY
start=$(date +%s)
if [ -f "$dir/autoencoder.ckpt" ]; then
  "$bin/motion-train" --config "$dir/autoencoder.json" --resume
else
  "$bin/motion-train" --config "$dir/autoencoder.json"
fi
seconds=$(($(date +%s) - start))
"$bin/motion-eval" --model "$dir/autoencoder.ckpt" --clips "$dir/test.clips.bin" --all > "$dir/heldout.json"
"$bin/motion-eval" --model "$model" --clips "$dir/test.clips.bin" --all > "$dir/default.json"
# Each held-out set alone (m21's 296 windows would otherwise hide Xia's 18).
for s in "${held[@]}"; do
  mapfile -t t < <(takes_of "$s")
  [ -f "$dir/$s.clips.bin" ] || "$bin/motion-prep" -q -o "$dir/$s.clips.bin" "${t[@]}"
  "$bin/motion-eval" --model "$dir/autoencoder.ckpt" --clips "$dir/$s.clips.bin" --all > "$dir/heldout.$s.json"
done
python3 - "$dir" "$sets" "$seconds" "${#train[@]}" "${#test[@]}" << 'PY'
import json, sys
d, sets, seconds, ntrain, ntest = sys.argv[1:]
h, m = json.load(open(f"{d}/heldout.json")), json.load(open(f"{d}/default.json"))
by_set = {s: json.load(open(f"{d}/heldout.{s}.json")) for s in sets.split(",")}
r = dict(held_out=sets.split(","), train_takes=int(ntrain), test_takes=int(ntest),
         windows=h["windows"], train_seconds=int(seconds),
         held_out_model_mpjpe_cm=h["autoencoder_mpjpe_cm"],
         held_out_model_mpjpe_cm_by_set={s: e["autoencoder_mpjpe_cm"] for s, e in by_set.items()},
         windows_by_set={s: e["windows"] for s, e in by_set.items()},
         default_model_mpjpe_cm=m["autoencoder_mpjpe_cm"],
         mean_pose_mpjpe_cm=h["mean_pose_mpjpe_cm"])
json.dump(r, open(f"{d}/result.json", "w"), indent=2)
split = ", ".join(f"{s} {e['autoencoder_mpjpe_cm']:.2f} ({e['windows']} windows)" for s, e in by_set.items())
print(f"held out {sets}: {ntest} takes, {h['windows']} windows; autoencoder MPJPE {r['held_out_model_mpjpe_cm']:.2f} cm "
      f"never seen ({split}), {r['default_model_mpjpe_cm']:.2f} cm by the default model (trained on them), mean pose "
      f"{r['mean_pose_mpjpe_cm']:.2f} cm; trained on {ntrain} takes ({seconds} s of training in this call)")
PY
