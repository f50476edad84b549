# The prelude every script sources (`source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"`):
# strict mode, the repository root as the working directory, and where the built tools and the
# shared data are, so that each script names them the same way.
#
#   root          the repository root, absolute; the script runs from it
#   caller        the directory the script was started from (see caller_path)
#   BUILD_DIR     the build directory, relative to the root (default build)
#   bin           $BUILD_DIR/apps, the built tools
#   STRIDER_DATA  the shared data, relative to the root (default ../shared/data, the data
#                 beside the repository); data is the same
#   model         the model the evaluations measure: MODEL, else the committed default model
#
# BUILD_DIR, STRIDER_DATA and MODEL keep what the environment gives; nothing is exported that
# was not.
set -euo pipefail
caller="$PWD"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
BUILD_DIR="${BUILD_DIR:-build}"
bin="$BUILD_DIR/apps"
STRIDER_DATA="${STRIDER_DATA:-../shared/data}"
data="$STRIDER_DATA"
model="${MODEL:-samples/models/bandai-locomotion.ckpt}"

# A path given on a script's command line, as the caller meant it: relative paths are relative
# to the directory the script was started from, not to the root it now runs in.
caller_path() {
  case "$1" in
    /*) printf '%s\n' "$1" ;;
    *) printf '%s\n' "$caller/$1" ;;
  esac
}
