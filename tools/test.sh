#!/usr/bin/env bash
# Installs what is missing, builds everything with warnings as errors, and runs the whole test
# suite with ctest: unit, golden, property and corpus tests, and short fuzz runs (60 s and 45 s) of
# the MIDI file and MusicXML readers under ASan and UBSan. The corpus is read from $KENBAN_CORPUS (default
# ../shared/corpus); tests that need it skip with a message when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh --tests
jobs="$(nproc)"
cmake -S . -B build-test -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKENBAN_WERROR=ON >/dev/null
cmake --build build-test -j"$jobs"
ctest --test-dir build-test --output-on-failure -j"$jobs" --timeout 900
