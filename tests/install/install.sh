#!/bin/sh
# Installs the build into a scratch prefix (copying nothing else) and runs the main job there
# from another folder (main-job.sh). Usage: install.sh BUILD_DIR SCRATCH VIEW(ON|OFF)
set -eu
build=$1 scratch=$2 view=$3
rm -rf "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
sh "$(dirname "$0")/main-job.sh" "$scratch/prefix" "$scratch/elsewhere" "$view"
