#!/usr/bin/env bash
# Builds the libFuzzer harness for the BVH parser and runs it.
#
#   scripts/dev/fuzz.sh [SECONDS]    # default 600
#
# Builds in build-fuzz/ with clang (-DSTRIDER_FUZZ=ON -DSTRIDER_TESTS=OFF), seeds a corpus
# outside the repository from the golden BVH files plus small hand-written seeds, and runs
# fuzz_bvh_parse as one job. Nothing is written into the repository except build-fuzz/.
# Needs clang and its runtime (scripts/dev/setup.sh --fuzz). Takes SECONDS, after a build of a
# few minutes on one core.
#
# Environment:
#   FUZZ_WORK      work directory (default /tmp/strider-fuzz): corpus/, seeds/, artifacts/
#   FUZZ_BUILD     build directory (default <repo>/build-fuzz)
#   STRIDER_DATA   shared data directory (default <repo>/../shared/data); seeds from golden/*.bvh
#   FUZZ_WERROR    ON/OFF for -DSTRIDER_WERROR (default OFF: clang may warn where g++ does not)
#   FUZZ_KEEP_GOING  1 (default): libFuzzer's fork mode with one worker (-fork=1), which keeps
#                  going after crashes, timeouts and OOMs for the whole SECONDS (each one is
#                  saved under artifacts/); 0: one plain process that stops at the first one
#   FUZZ_SUPPRESS  known findings for the harness to set aside (STRIDER_FUZZ_SUPPRESS), e.g.
#                  nul-column,brace-name,lying-frames; see tests/fuzz/fuzz_bvh_parse.cpp
#   FUZZ_ARGS      extra libFuzzer arguments
#   FUZZ_NO_BUILD=1  skip configure and build
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"

seconds="${1:-600}"
case "$seconds" in
  ''|*[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 2 ;;
esac

work="$(caller_path "${FUZZ_WORK:-/tmp/strider-fuzz}")"
build="$(caller_path "${FUZZ_BUILD:-$root/build-fuzz}")"
corpus="$work/corpus"
seeds="$work/seeds"
artifacts="$work/artifacts"
dict="$root/tests/fuzz/bvh.dict"

if [[ "${FUZZ_NO_BUILD:-0}" != 1 ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" \
    -DCMAKE_BUILD_TYPE=Debug \
    -DSTRIDER_FUZZ=ON -DSTRIDER_TESTS=OFF \
    -DSTRIDER_WERROR="${FUZZ_WERROR:-OFF}"
  # One compile job: the machine is shared.
  cmake --build "$build" --target fuzz_bvh_parse -j 1
fi
fuzzer="$build/tests/fuzz/fuzz_bvh_parse"
[[ -x "$fuzzer" ]] || { echo "$0: $fuzzer not built" >&2; exit 1; }

mkdir -p "$corpus" "$seeds" "$artifacts"

# Seeds: the golden files (copied, never committed) and small hand-written documents.
shopt -s nullglob
golden=("$data"/golden/*.bvh)
shopt -u nullglob
if ((${#golden[@]})); then
  cp -f "${golden[@]}" "$seeds/"
else
  echo "$0: warning: no golden BVH files under $data/golden" >&2
fi

# Valid heads of the golden files (hierarchy and the first 3 frames), small enough for -max_len:
# the whole files are longer than max_len and libFuzzer truncates them.
for f in "${golden[@]}"; do
  base="$(basename "$f" .bvh)"
  awk -v n=3 '
    state == 0 { print; if ($0 ~ /^[ \t]*MOTION/) state = 1; next }
    state == 1 { cr = ($0 ~ /\r$/) ? "\r" : ""; print "Frames: " n cr; state = 2; next }
    state == 2 { print; state = 3; next }
    k < n      { print; k++ }' "$f" > "$seeds/${base}_head.bvh"
done

# Tiny valid file: ROOT with 6 channels, End Site, two frames.
printf '%s\n' \
  'HIERARCHY' 'ROOT Hips' '{' '	OFFSET 0 0 0' \
  '	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation' \
  '	End Site' '	{' '		OFFSET 0 1 0' '	}' '}' \
  'MOTION' 'Frames: 2' 'Frame Time: 0.0333333' \
  '0 90 0 0 0 0' '1.5 90.25 -0.5 10 -20 30' > "$seeds/tiny.bvh"

# The same with CRLF line ends.
sed 's/$/\r/' "$seeds/tiny.bvh" > "$seeds/tiny_crlf.bvh"

# Zero frames.
printf '%s\n' \
  'HIERARCHY' 'ROOT root' '{' '  OFFSET 1 2 3' '  CHANNELS 3 Xposition Yposition Zposition' \
  '  End Site' '  {' '    OFFSET 0 0 1' '  }' '}' \
  'MOTION' 'Frames: 0' 'Frame Time: 0.01' > "$seeds/zero_frames.bvh"

# 3-channel non-root joints, names with spaces and ':', mixed case keywords, '{' on the name line.
printf '%s\n' \
  'HIERARCHY' 'ROOT mixamorig:Hips' '{' '	OFFSET 0 100 0' \
  '	CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation' \
  '	JOINT Left Up Leg {' '		OFFSET 10 -5 .5' '		CHANNELS 3 Zrotation Xrotation Yrotation' \
  '		joint Left Leg' '		{' '			offset 0 -40 1e-3' '			channels 3 Yrotation Xrotation Zrotation' \
  '			End Site' '			{' '				OFFSET 0 -40 0' '			}' '		}' '	}' \
  '	JOINT Spine' '	{' '		OFFSET 0 +10 0' '		CHANNELS 3 Xrotation Yrotation Zrotation' \
  '		End Site' '		{' '			OFFSET 0 10 0' '		}' '	}' '}' \
  'MOTION' 'Frames:	3' 'Frame Time:	0.008333' \
  '0 100 0 0 0 0 1 2 3 4 5 6 7 8 9' \
  '' \
  '0.5 100.5 -0.5 1e1 -2E-1 +3 4 5 6 7 8 9 -0 .25 1' \
  '1 101 -1 0 0 0 0 0 0 0 0 0 0 0 0' > "$seeds/three_channel_joints.bvh"

# Joints without channels, a root without channels, two roots, tabs and a BOM.
{
  printf '\xef\xbb\xbf'
  printf '%s\n' \
    'HIERARCHY' 'ROOT A' '{' 'OFFSET 0 0 0' 'JOINT B' '{' 'OFFSET 1 0 0' 'CHANNELS 1 Zrotation' \
    'End Site' '{' 'OFFSET 1 0 0' '}' '}' '}' \
    'ROOT C' '{' 'OFFSET 0 0 0' 'CHANNELS 2 Yrotation Xposition' '}' \
    'MOTION' 'Frames: 1' 'Frame Time: 1' '	45	-1.25	7	'
} > "$seeds/two_roots_bom.bvh"

# Lone CR line ends.
tr '\n' '\r' < "$seeds/zero_frames.bvh" > "$seeds/zero_frames_cr.bvh"

# The seeds join whatever corpus earlier runs left.
cp -f "$seeds"/* "$corpus/"

args=(
  -max_len=65536
  -timeout=10
  -rss_limit_mb=2048
  -max_total_time="$seconds"
  -print_final_stats=1
  -artifact_prefix="$artifacts/"
)
[[ -f "$dict" ]] && args+=(-dict="$dict")
if [[ "${FUZZ_KEEP_GOING:-1}" == 1 ]]; then
  args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
fi
# shellcheck disable=SC2206
extra=(${FUZZ_ARGS:-})

if [[ -n "${FUZZ_SUPPRESS:-}" ]]; then export STRIDER_FUZZ_SUPPRESS="$FUZZ_SUPPRESS"; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

echo "+ $fuzzer ${args[*]} ${extra[*]} $corpus"
exec "$fuzzer" "${args[@]}" "${extra[@]}" "$corpus"
