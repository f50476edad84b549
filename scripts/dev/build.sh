#!/usr/bin/env bash
# Configures and builds strider in BUILD_DIR (default build/), Release unless BUILD_TYPE says
# otherwise, on every core. Needs the packages scripts/dev/setup.sh installs. About 3 minutes
# from nothing on 2 idle cores (the tests included); seconds when nothing changed.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"
