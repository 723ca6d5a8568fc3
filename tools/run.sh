#!/usr/bin/env bash
# The main job: install what is missing, build kenban, and open its window on the built-in default
# piece (Bach, Prelude in C major BWV 846): the hands play it ahead of you, and a keyboard at the
# MIDI input is followed through it. With no display (no $DISPLAY or $WAYLAND_DISPLAY) it plans the
# piece instead and prints its fingering, and says how to draw the window's picture offscreen.
# Extra arguments go to `kenban` (e.g. tools/run.sh --piece some.mid --mode wait).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DKENBAN_TESTS=OFF >/dev/null
cmake --build build --target kenban -j"$(nproc)"
if [[ -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ]]; then
  exec build/kenban "$@"
fi
echo "run.sh: no display here, so no window; the plan of the piece instead." >&2
echo "run.sh: (build/kenban render --video demo.mp4 --to 60 --audio draws the window's picture offscreen)" >&2
exec build/kenban plan
