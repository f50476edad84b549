#!/usr/bin/env bash
# Installs what strider needs to build (and, with --blender, to run the Blender import check)
# from Debian/Ubuntu packages. Idempotent: only missing packages are installed.
set -euo pipefail

packages=(build-essential cmake pkg-config libeigen3-dev libcli11-dev nlohmann-json3-dev libspdlog-dev catch2 libcairo2-dev python3)
for arg in "$@"; do
  case "$arg" in
    --blender) packages+=(blender) ;;
    --fuzz) packages+=(clang libclang-rt-dev) ;;
    -h|--help) echo "usage: scripts/setup.sh [--blender] [--fuzz]"; exit 0 ;;
    *) echo "error: unknown option '$arg' (usage: scripts/setup.sh [--blender] [--fuzz])" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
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
