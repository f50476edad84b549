#!/usr/bin/env bash
# The autoencoder comparisons of configs/README.md: the default config (PReLU, repeat
# unpooling, l1 0.01) against ReLU, random-slot unpooling and other l1 weights, each trained for
# the same number of epochs from the same seed on runs/bandai-locomotion.clips.bin, then
# evaluated on the validation takes. Resumes what a previous run left in runs/compare/.
# Needs the build and the shared data; 6-9 minutes a variant on 2 cores with the defaults, so
# about 40 minutes for the five.
# Usage: scripts/eval/compare-autoencoders.sh [EPOCHS [THREADS]]   (defaults 10 and 1)
# Prints a Markdown table; each variant's metrics are in runs/compare/<name>.json.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
epochs="${1:-10}"
threads="${2:-1}"
mkdir -p runs/compare
[ -f runs/bandai-locomotion.clips.bin ] ||
  "$bin/motion-prep" -q -o runs/bandai-locomotion.clips.bin "$data/bandai-locomotion"
variants=(
  "default:prelu:repeat:0.01"
  "relu:relu:repeat:0.01"
  "random-unpool:prelu:random:0.01"
  "l1-0.1:prelu:repeat:0.1"
  "l1-0.001:prelu:repeat:0.001"
)
for v in "${variants[@]}"; do
  IFS=: read -r name activation unpool l1 <<< "$v"
  config="runs/compare/$name.json"
  ckpt="runs/compare/$name.ckpt"
  sed -e "s|\"output\": *\"[^\"]*\"|\"output\": \"$ckpt\"|" \
      -e "s|\"epochs\": *[0-9]*|\"epochs\": $epochs|" \
      -e "s|\"threads\": *[0-9]*|\"threads\": $threads|" \
      -e "s|\"activation\": *\"[a-z]*\"|\"activation\": \"$activation\"|" \
      -e "s|\"unpool\": *\"[a-z]*\"|\"unpool\": \"$unpool\"|" \
      -e "s|\"l1\": *[0-9.e-]*|\"l1\": $l1|" configs/autoencoder.json > "$config"
  if [ -f "$ckpt" ]; then
    "$bin/motion-train" -q --config "$config" --resume
  else
    "$bin/motion-train" -q --config "$config"
  fi
  "$bin/motion-eval" --model "$ckpt" --clips runs/bandai-locomotion.clips.bin > "runs/compare/$name.metrics.json"
done
echo "| variant | activation | unpool | l1 | validation loss | autoencoder MPJPE (cm) |"
echo "|---|---|---|---|---|---|"
for v in "${variants[@]}"; do
  IFS=: read -r name activation unpool l1 <<< "$v"
  loss=$(tail -n 1 "runs/compare/$name.ckpt.csv" | cut -d, -f3)
  mpjpe=$(sed -n 's/.*"autoencoder_mpjpe_cm": *\([0-9.]*\).*/\1/p' "runs/compare/$name.metrics.json")
  printf '| %s | %s | %s | %s | %.4f | %.3f |\n' "$name" "$activation" "$unpool" "$l1" "$loss" "$mpjpe"
done
