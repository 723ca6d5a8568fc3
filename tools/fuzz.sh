#!/usr/bin/env bash
# Fuzzes a file reader with libFuzzer (clang, ASan + UBSan) for SECONDS (default 60): smf, the
# Standard MIDI File reader, or musicxml, the MusicXML reader.
# Builds tests/fuzz's fuzz_READER in build-fuzz/, seeds a temporary work corpus from the shared
# corpus (smf/ for smf; the .xml, .musicxml and .mxl scores for musicxml; never the repository), and exits
# non-zero on any crash, leak, hang or memory blow-up. Crash inputs are kept in
# build-fuzz/fuzz-artifacts/. Prints exec/s and coverage (cov, ft) at the end.
# Usage: tools/fuzz.sh smf|musicxml [SECONDS]     Environment: KENBAN_CORPUS (default ../shared/corpus)
set -euo pipefail

reader="${1:-}"
seconds="${2:-60}"
if ! [[ "$reader" =~ ^(smf|musicxml)$ && "$seconds" =~ ^[0-9]+$ ]]; then
  echo "usage: $0 smf|musicxml [SECONDS]" >&2
  exit 2
fi
name="fuzz_$reader"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
corpus="${KENBAN_CORPUS:-$root/../shared/corpus}"

for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "$name: $tool not found" >&2; exit 2; }
done
generator=()
command -v ninja >/dev/null && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)

CC=clang CXX=clang++ cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKENBAN_FUZZ=ON -DKENBAN_TESTS=OFF >/dev/null
cmake --build "$build" --target "$name" -j2

work="$(mktemp -d "${TMPDIR:-/tmp}/kenban-$name.XXXXXX")"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus" "$build/fuzz-artifacts"
seeds=0
if [ "$reader" = smf ]; then
  seedDirs=("$corpus/smf"); pattern=(-type f); maxLen=8192
else
  seedDirs=("$corpus/scores" "$corpus/performances"); pattern=(-type f '(' -name '*.xml' -o -name '*.musicxml' -o -name '*.mxl' ')')
  maxLen=1048576
fi
for dir in "${seedDirs[@]}"; do
  [ -d "$dir" ] || continue
  while IFS= read -r -d '' f; do
    seeds=$((seeds + 1))
    cp "$f" "$work/corpus/seed-$seeds-$(basename "$f")"
  done < <(find "$dir" "${pattern[@]}" -size -1024k -print0)
done
((seeds > 0)) || echo "$name: no seeds under $corpus; starting from nothing" >&2
echo "$name: $seeds seed files, $seconds s"

log="$work/fuzz.log"
set +e
# -timeout: one input taking 10 s counts as a hang; -rss_limit_mb: unbounded memory is a failure.
"$build/tests/fuzz/$name" "$work/corpus" -max_total_time="$seconds" -max_len="$maxLen" -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/" >"$log" 2>&1
status=$?
set -e

final="$(grep -E 'cov: [0-9]+' "$log" | tail -n 1 || true)"
cov="$(sed -nE 's/.*cov: ([0-9]+).*/\1/p' <<<"$final")"
ft="$(sed -nE 's/.*ft: ([0-9]+).*/\1/p' <<<"$final")"
execs="$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
runs="$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
[ -n "$execs" ] || execs="$(sed -nE 's/.*exec\/s: ([0-9]+).*/\1/p' <<<"$final")"
echo "$name: last status line: ${final:-none}"
echo "$name: runs ${runs:-?}, exec/s ${execs:-?}, cov ${cov:-?}, ft ${ft:-?}"

if [ "$status" -ne 0 ]; then
  echo "$name: FAILED (libFuzzer exit status $status); log follows, inputs in $build/fuzz-artifacts/" >&2
  tail -n 60 "$log" >&2
  exit 1
fi
echo "$name: no crash"
