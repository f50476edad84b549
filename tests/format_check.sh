#!/bin/sh
# CTest's format_check: every .h and .cpp file git tracks is as clang-format writes it with the
# project's .clang-format (clang-format --dry-run -Werror on each). Prints the files that drift,
# with their first differences, and exits 1; exits 77 (CTest: skipped) without clang-format
# (scripts/dev/setup.sh installs it) or outside a git checkout. A few seconds.
# Usage: tests/format_check.sh CLANG_FORMAT SOURCE_DIR
# Fix the drift with: clang-format -i $(git ls-files '*.h' '*.cpp')
set -u
clang_format="$1"
cd "$2" || exit 1
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "format_check: SKIP: clang-format not found (scripts/dev/setup.sh installs it)" >&2
  exit 77
fi
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "format_check: SKIP: $2 is not a git checkout (the files checked are git's)" >&2
  exit 77
fi
list="$(mktemp)"
trap 'rm -f "$list"' EXIT
git ls-files '*.h' '*.cpp' > "$list"
checked=0 drifting=0
while IFS= read -r file; do
  [ -f "$file" ] || continue  # removed in the working tree, not yet in git
  checked=$((checked + 1))
  if ! out="$("$clang_format" --dry-run -Werror "$file" 2>&1)"; then
    drifting=$((drifting + 1))
    echo "$file: $(printf '%s\n' "$out" | grep -c 'error:') places differ, first:"
    printf '%s\n' "$out" | head -n 3 | sed 's/^/  /'
  fi
done < "$list"
if [ "$drifting" -gt 0 ]; then
  echo "format_check: $drifting of $checked files drift from .clang-format ($("$clang_format" --version))"
  exit 1
fi
echo "format_check: all $checked files as .clang-format writes them"
