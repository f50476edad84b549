#!/bin/sh
# The main job run from a fresh folder with nothing but an installed tree: the tools must find
# the model, configs and path spec relative to themselves (no environment points back at the
# source tree), and --help must name that data folder. Usage: main-job.sh PREFIX FOLDER VIEW(ON|OFF)
set -eu
prefix=$1 folder=$2 view=$3
mkdir -p "$folder"
cd "$folder"
unset STRIDER_MODEL STRIDER_CONFIGS
"$prefix/bin/motion-synth" --help | grep -F "Data: $prefix/share/strider " >/dev/null || {
  echo "motion-synth --help does not name $prefix/share/strider"; exit 1; }
"$prefix/bin/motion-synth" -q --style elderly --path "$prefix/share/strider/paths/circle.json" -o out.bvh
"$prefix/bin/bvh-info" out.bvh
if [ "$view" = ON ]; then
  "$prefix/bin/motion-view" -q out.bvh -o out.html
  test -s out.html
  echo "wrote out.bvh and out.html in $folder"
else
  echo "wrote out.bvh in $folder (motion-view has no three.js in this build)"
fi
