#!/usr/bin/env bash
# Installs what kenban needs to build and test on Debian 12, with apt-get, only where missing.
# Usage: tools/setup.sh            (build dependencies)
#        tools/setup.sh --tests    (also the test tools: clang with libFuzzer, Google Benchmark,
#                                   jackd for the live MIDI tests, Xvfb for the window tests)
set -euo pipefail

# libjack-jackd2-dev is named so that librtmidi-dev's JACK dependency is JACK 2's: left to itself apt
# picks JACK 1's libjack-dev, and a later install of jackd2 (the test tools) removes it and RtMidi's
# headers with it.
packages=(
  build-essential cmake ninja-build g++ pkg-config
  libglm-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libpugixml-dev libzip-dev
  libgtest-dev libgmock-dev
  librtmidi-dev libjack-jackd2-dev libusb-1.0-0-dev
  libglfw3-dev libimgui-dev libstb-dev libgl-dev libegl-dev libopengl-dev libgl1-mesa-dri libegl-mesa0
  ffmpeg fluidsynth timgm6mb-soundfont
)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(libbenchmark-dev clang libclang-rt-14-dev jackd2 xvfb)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

still_missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    still_missing+=("$p")
  fi
done
if ((${#still_missing[@]} > 0)); then
  echo "setup: not installed after apt-get: ${still_missing[*]}" >&2
  exit 1
fi
