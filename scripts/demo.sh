#!/usr/bin/env bash
# The main job for now: set up, build, and summarise the golden takes with bvh-info.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh >/dev/null
data="${STRIDER_DATA:-../shared/data}"
"${BUILD_DIR:-build}"/apps/bvh-info "$data"/golden/*.bvh
