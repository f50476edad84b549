#!/bin/sh
# Builds the Debian package with CPack, unpacks it with `dpkg -x` into a scratch root and runs the
# main job from there (main-job.sh): the package alone must hold the tools and their data. Where
# lintian is installed, it must report no errors on the package. Exits 77 (skipped) without
# dpkg-deb. Usage: deb.sh BUILD_DIR SCRATCH VIEW(ON|OFF)
set -eu
build=$1 scratch=$2 view=$3
command -v dpkg-deb >/dev/null || { echo "skipped: no dpkg-deb"; exit 77; }
rm -rf "$scratch"
mkdir -p "$scratch/out" "$scratch/root"
start=$(date +%s)
(cd "$build" && cpack -G DEB -B "$scratch/out" >/dev/null)
echo "cpack: $(($(date +%s) - start)) s"
deb=$(ls "$scratch"/out/strider_*_amd64.deb)
echo "package $(basename "$deb"), Depends: $(dpkg-deb -f "$deb" Depends)"
dpkg -x "$deb" "$scratch/root"
usr=$scratch/root/usr
test -f "$usr/share/doc/strider/copyright" && test -f "$usr/share/doc/strider/NOTICE.md"
# Copies, not the build tree's links back into the source tree.
test ! -L "$usr/share/strider/models" && test -f "$usr/share/strider/models/bandai-locomotion.ckpt"
start=$(date +%s)
sh "$(dirname "$0")/main-job.sh" "$usr" "$scratch/elsewhere" "$view"
echo "main job: $(($(date +%s) - start)) s"
if command -v lintian >/dev/null; then
  start=$(date +%s)
  lintian --tag-display-limit 0 "$deb" >"$scratch/lintian.txt" 2>&1 || true
  cat "$scratch/lintian.txt"
  if grep -q '^E:' "$scratch/lintian.txt"; then echo "lintian reports errors"; exit 1; fi
  echo "lintian: no errors ($(($(date +%s) - start)) s)"
fi
echo "the package passes"
