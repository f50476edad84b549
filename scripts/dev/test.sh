#!/usr/bin/env bash
# Sets up (packages, Blender and Chromium included: scripts/dev/setup.sh), builds
# (scripts/dev/build.sh), and runs every test; arguments go to ctest (e.g. -R cli_, -L blender).
# The shared data is found through STRIDER_DATA (default: ../shared/data beside the
# repository). Needs apt (root or sudo) the first time. The tests take about 12 minutes on 2
# cores after the build.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
scripts/dev/setup.sh --blender --web
scripts/dev/build.sh
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" "$@"
