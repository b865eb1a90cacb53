#!/usr/bin/env bash
# Install the Debian packages a make target needs, only those missing.
# Usage: scripts/deps.sh [--no-sudo] GROUP...   (groups: unit, test, mcu, flash, viz, fuzz, lint)
#   unit: build and run the unit tests (a C compiler and CMocka);
#   test: build and run the host tree (libssl-dev: the messages' HMAC tags);
#   mcu: Cortex-M4F toolchain and QEMU;
#   flash: OpenOCD, to program a real board (`make flash BOARD=netduinoplus2`);
#   viz: Xvfb, Java and Tk for spy, watch and their tests;
#   fuzz: clang with libFuzzer and the sanitizer runtimes (`make fuzz`);
#   lint: cppcheck and clang (its C++ static analyzer) for `make lint`
# Quiet and quick when everything is there; one `apt-get update` otherwise.
# --no-sudo: install only when running as root; otherwise name what is
# missing in one line and exit 1 (`make test-unit` never asks for root).
set -euo pipefail

declare -A GROUP=(
  [unit]="libcmocka-dev"
  [test]="build-essential libcmocka-dev libbox2d-dev nlohmann-json3-dev libglib2.0-dev libssl-dev pkg-config python3-venv iproute2"
  [mcu]="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
  [flash]="openocd"
  [viz]="xvfb x11-utils imagemagick default-jre default-jdk-headless python3-tk libtk8.6 fonts-dejavu-core"
  [fuzz]="clang libclang-rt-14-dev"
  [lint]="cppcheck clang"
)

no_sudo=0
if [[ ${1:-} == --no-sudo ]]; then no_sudo=1; shift; fi

want=()
for g in "$@"; do
  [[ -n "${GROUP[$g]+x}" ]] || { echo "error: scripts/deps.sh: unknown group '$g'" >&2; exit 2; }
  for p in ${GROUP[$g]}; do want+=("$p"); done
done

# Not Debian: nothing to check against; the build says what it lacks.
if [[ $no_sudo -eq 1 ]] && ! command -v dpkg-query >/dev/null; then
  echo "deps: no dpkg-query: not checking ${want[*]}" >&2
  exit 0
fi

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  if [[ $no_sudo -eq 1 ]]; then
    echo "error: missing Debian package(s) ${missing[*]}: install as root with 'apt-get install ${missing[*]}' (or run 'sudo make deps')" >&2
    exit 1
  fi
  sudo="sudo"
fi
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq >/dev/null
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
