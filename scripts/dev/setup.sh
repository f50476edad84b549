#!/usr/bin/env bash
# Installs what strider needs to build (and, with --blender, to run the Blender import check;
# with --web, Chromium for motion-view's browser test) from Debian/Ubuntu packages, then the
# locked three.js for motion-view (`npm ci` in libview/web-deps/ when its node_modules is missing or
# stale), and clang-format for the format check (CTest's format_check). Needs root or sudo for
# apt-get, and the network for apt and npm. Idempotent: only missing packages are installed;
# seconds when everything is there, minutes for a fresh machine.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"

packages=(build-essential cmake pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev libspdlog-dev catch2 libcairo2-dev libgif-dev libwebp-dev python3 libopenmpi-dev openmpi-bin clang-format)
for arg in "$@"; do
  case "$arg" in
    --blender) packages+=(blender) ;;
    --fuzz) packages+=(clang libclang-rt-dev) ;;
    --web) packages+=(chromium) ;;
    -h|--help) echo "usage: scripts/dev/setup.sh [--blender] [--fuzz] [--web]"; exit 0 ;;
    *) echo "error: unknown option '$arg' (usage: scripts/dev/setup.sh [--blender] [--fuzz] [--web])" >&2; exit 2 ;;
  esac
done

# zlib compresses the three.js that motion-view embeds; Node.js and npm install it
# (a Node.js that brings its own npm is kept).
packages+=(zlib1g-dev)
# The Debian package (`cpack -G DEB`, CTest install_deb): file and dpkg-shlibdeps (dpkg-dev) for
# its Depends, lintian to check it.
packages+=(file dpkg-dev lintian)
command -v npm >/dev/null || packages+=(nodejs npm)

# libview/web-deps/node_modules is stale when its three.js is not the version its package-lock.json locks.
web_stale() {
  local locked installed
  locked=$(node -p "require('./libview/web-deps/package-lock.json').packages['node_modules/three'].version")
  installed=$(node -p "require('./libview/web-deps/node_modules/three/package.json').version" 2>/dev/null || true)
  [ "$locked" != "$installed" ]
}
install_web() {
  if web_stale; then
    echo "setup: npm ci (three.js for motion-view)"
    (cd libview/web-deps && npm ci --no-audit --no-fund)
  fi
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  install_web
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
install_web
