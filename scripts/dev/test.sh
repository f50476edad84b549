#!/usr/bin/env bash
# Sets up (packages, Blender and Chromium included: scripts/dev/setup.sh), builds
# (scripts/dev/build.sh), and runs every test; arguments go to ctest (e.g. -R cli_, -L blender).
# The shared data is found through STRIDER_DATA (default: ../shared/data beside the
# repository). Needs apt (root or sudo) the first time. About 8 minutes from a fresh clone on an
# idle 2-core machine, build included (3 of them the build); three times that on a busy one.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
scripts/dev/setup.sh --blender --web
scripts/dev/build.sh
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" "$@"
