#!/usr/bin/env bash
# Sets up (packages, Blender included), builds, and runs every test. The shared data is found
# through STRIDER_DATA (default: ../shared/data beside the repository).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --blender --web
scripts/build.sh
build_dir="${BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
