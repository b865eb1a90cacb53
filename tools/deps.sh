#!/usr/bin/env bash
# Install the Debian packages a make target needs, only those missing.
# Usage: tools/deps.sh GROUP...   (groups: test, mcu, viz)
#   test: build and run the host tree;  mcu: Cortex-M4F toolchain and QEMU;
#   viz: Xvfb, Java and Tk for spy, watch and their tests
# Quiet and quick when everything is there; one `apt-get update` otherwise.
set -euo pipefail

declare -A GROUP=(
  [test]="build-essential libcmocka-dev libbox2d-dev nlohmann-json3-dev libglib2.0-dev pkg-config python3-venv iproute2"
  [mcu]="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
  [viz]="xvfb x11-utils imagemagick default-jre default-jdk-headless python3-tk libtk8.6 fonts-dejavu-core"
)

want=()
for g in "$@"; do
  [[ -n "${GROUP[$g]+x}" ]] || { echo "error: tools/deps.sh: unknown group '$g'" >&2; exit 2; }
  for p in ${GROUP[$g]}; do want+=("$p"); done
done

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq >/dev/null
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
