#!/usr/bin/env bash
# Blender as the reference client: for every golden take and one take of each other shared
# skeleton (Xia, m21), bvh-edit writes the identity rewrite, a 60 fps resample and a mirror,
# motion-repair (with the default model) a repaired take, motion-synth the take's style along
# samples/paths/s-curve.json on the take's skeleton, and bvh-retarget the take onto another
# golden skeleton (and, once, the README's main command: --style elderly along
# samples/paths/circle.json); fk_positions gives our joint positions at the first, middle and
# last frame; Blender's own BVH importer must put every bone head within 1 mm of them, with the
# same frame and bone counts (check_import.py beside this script, one Blender run for all files).
# CTest runs it as blender_import_golden. Needs the built tools and Blender; about half a minute.
#
# Usage: tests/blender/check-blender.sh [BUILD_DIR]   (default: $BUILD_DIR or build under the
#   repository root; nothing is built here)
# Environment: STRIDER_DATA (default: ../shared/data from the repository root), BLENDER,
#   BVH_EDIT, MOTION_REPAIR, MOTION_SYNTH, BVH_RETARGET, FK_POSITIONS (default: blender,
#   BUILD_DIR/apps/{bvh-edit,motion-repair,motion-synth,bvh-retarget},
#   BUILD_DIR/tests/blender/fk_positions),
#   KEEP_TMP=1 keeps the work directory.
# Exit: 0 all passed, 1 a failure, 77 Blender is not installed (skip), 2 usage.
source "$(dirname "${BASH_SOURCE[0]}")/../../scripts/lib.sh"

script_file="$root/tests/blender/check-blender.sh"
if [[ $# -gt 1 || ${1:-} == -h || ${1:-} == --help ]]; then
  sed -n '2,19s/^# \{0,1\}//p' "$script_file"
  exit 2
fi
build="$BUILD_DIR"
[[ $# -eq 1 ]] && build="$(caller_path "$1")"
blender="${BLENDER:-blender}"
bvh_edit="${BVH_EDIT:-$build/apps/bvh-edit}"
motion_repair="${MOTION_REPAIR:-$build/apps/motion-repair}"
motion_synth="${MOTION_SYNTH:-$build/apps/motion-synth}"
bvh_retarget="${BVH_RETARGET:-$build/apps/bvh-retarget}"
fk_positions="${FK_POSITIONS:-$build/tests/blender/fk_positions}"
script="$root/tests/blender/check_import.py"

if ! command -v "$blender" >/dev/null 2>&1; then
  echo "check-blender: SKIP: Blender not found ('$blender'); install it (apt-get install blender) or set BLENDER" >&2
  exit 77
fi
for tool in "$bvh_edit" "$motion_repair" "$motion_synth" "$bvh_retarget" "$fk_positions"; do
  if [[ ! -x $tool ]]; then
    echo "check-blender: error: $tool not found or not executable; build first (cmake --build $build)" >&2
    exit 1
  fi
done
shopt -s nullglob
takes=("$data"/golden/*.bvh "$data"/other-skeletons/xia/neutral_01_000.bvh
  "$data"/other-skeletons/m21/content_walk.bvh)
shopt -u nullglob
if [[ ${#takes[@]} -eq 0 ]]; then
  echo "check-blender: error: no golden takes in $data/golden (set STRIDER_DATA)" >&2
  exit 1
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/check-blender.XXXXXX")"
if [[ ${KEEP_TMP:-0} == 1 ]]; then
  echo "check-blender: keeping $tmp"
else
  trap 'rm -rf "$tmp"' EXIT
fi

variants=(identity fps60 mirror repaired synth retargeted)
# A retargeted take goes onto the CMU golden skeleton, the CMU take onto a Bandai one.
cmu_target="$data/golden/cmu_131_01.bvh"
bandai_target="$data/golden/dataset-2_walk_normal_013.bvh"
rows=()          # "take variant file" for every case, in order
declare -A early # file -> reason it failed before Blender
blender_args=()
for take in "${takes[@]}"; do
  name="$(basename "$take" .bvh)"
  [[ -f $take ]] || continue
  case "$take" in
    */cmu_* | */xia/*) unit=0.0254/0.45 ;;  # CMU and Xia: inches scaled by 0.45
    *) unit=0.01 ;;                         # Bandai and m21: centimetres
  esac
  for variant in "${variants[@]}"; do
    case "$variant" in
      identity) opts=() ;;
      fps60) opts=(--fps 60) ;;
      mirror) opts=(--mirror) ;;
    esac
    out="$tmp/$name.$variant.bvh"
    rows+=("$name $variant $out")
    out_unit="$unit"
    if [[ $variant == retargeted ]]; then
      target="$cmu_target" out_unit=0.0254/0.45
      [[ $take == */cmu_* ]] && target="$bandai_target" out_unit=0.01
      if ! "$bvh_retarget" -q "$take" --to "$target" -o "$out" 2>"$out.err"; then
        early[$out]="bvh-retarget failed: $(head -n 1 "$out.err")"
        continue
      fi
    elif [[ $variant == synth ]]; then
      if ! "$motion_synth" -q --content "$take" --path "$root/samples/paths/s-curve.json" -o "$out" 2>"$out.err"; then
        early[$out]="motion-synth failed: $(head -n 1 "$out.err")"
        continue
      fi
    elif [[ $variant == repaired ]]; then
      if ! "$motion_repair" -q "$take" -o "$out" 2>"$out.err"; then
        early[$out]="motion-repair failed: $(head -n 1 "$out.err")"
        continue
      fi
    elif ! "$bvh_edit" -q "$take" ${opts[@]+"${opts[@]}"} -o "$out" 2>"$out.err"; then
      early[$out]="bvh-edit failed: $(head -n 1 "$out.err")"
      continue
    fi
    if ! "$fk_positions" "$out" 0 middle -1 >"$out.json" 2>"$out.err"; then
      early[$out]="fk_positions failed: $(head -n 1 "$out.err")"
      continue
    fi
    blender_args+=(--unit "$out_unit" "$out" "$out.json")
  done
done

# The README's main command: a style of the model along a path spec, on the model's skeleton.
out="$tmp/main-command.bvh"
rows+=("main-command elderly-circle $out")
if ! "$motion_synth" -q --style elderly --path "$root/samples/paths/circle.json" -o "$out" 2>"$out.err"; then
  early[$out]="motion-synth failed: $(head -n 1 "$out.err")"
elif ! "$fk_positions" "$out" 0 middle -1 >"$out.json" 2>"$out.err"; then
  early[$out]="fk_positions failed: $(head -n 1 "$out.err")"
else
  blender_args+=(--unit 0.01 "$out" "$out.json")
fi

log="$tmp/blender.log"
blender_rc=0
if [[ ${#blender_args[@]} -gt 0 ]]; then
  "$blender" -b --factory-startup --python-exit-code 1 --python "$script" -- \
    "${blender_args[@]}" >"$log" 2>&1 || blender_rc=$?
else
  : >"$log"
fi

field() {  # field KEY LINE: the value of KEY=VALUE in a summary line, or -
  local v
  v="$(sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<"$2")"
  echo "${v:--}"
}

failures=0
fmt='%-36s %-8s %-9s %-7s %-9s %-12s %-16s %s\n'
# shellcheck disable=SC2059
printf "$fmt" take variant frames bones fps max_err_mm worst result
for row in "${rows[@]}"; do
  read -r name variant out <<<"$row"
  line="$(grep -F "check_import: OK file=$out " "$log" || grep -F "check_import: FAIL file=$out " "$log" || true)"
  if [[ -n ${early[$out]:-} ]]; then
    result="FAIL ${early[$out]}"
  elif [[ $line == "check_import: OK "* ]]; then
    result=ok
  elif [[ $line == *max_err_mm=* ]]; then
    result="FAIL (over 1 mm)"
  elif [[ -n $line ]]; then
    result="FAIL ${line#* file="$out" }"
  else
    result="FAIL no result from Blender"
  fi
  [[ $result == ok ]] || failures=$((failures + 1))
  # shellcheck disable=SC2059
  printf "$fmt" "$name" "$variant" "$(field frames "$line")" "$(field bones "$line")" \
    "$(field fps "$line")" "$(field max_err_mm "$line")" "$(field worst "$line")" "$result"
done

if [[ $failures -gt 0 || $blender_rc -ne 0 ]]; then
  echo "check-blender: FAILED: $failures of ${#rows[@]} cases (Blender exit $blender_rc); from the Blender log:" >&2
  grep -E 'check_import: (FAIL|error)|Traceback|Error' "$log" >&2 || tail -n 20 "$log" >&2
  echo "check-blender: rerun with KEEP_TMP=1 to keep the outputs and the full Blender log" >&2
  exit 1
fi
echo "check-blender: all ${#rows[@]} cases passed (Blender import within 1 mm of our FK)"
