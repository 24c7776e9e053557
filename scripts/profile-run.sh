#!/usr/bin/env bash
# Where a protocol run's time goes, as against one step of `vem bench` (profile-step.sh): runs
# `vem run SCENE` on THREADS threads, waits until it has printed expansion cycle AFTER (growth
# and the first cycles are not profiled; off a terminal the run prints every 10th cycle, so AFTER
# is a multiple of 10), then `perf record -e cpu-clock` attaches to it for
# SECONDS and the run is stopped. The shares by library and symbol go to
# OUT/profile-run-<threads>-thread(s).txt, headed by the binary's version line, the command, the
# progress lines the run printed while profiled, and perf's own header (machine, command).
# Run by hand on a quiet machine, after a Release build (bash scripts/setup.sh).
#   bash scripts/profile-run.sh SCENE [AFTER=10] [SECONDS=120] [THREADS=2] [OUT=results/bench]
# VEM=path/to/vem profiles another binary (an A/B against an older build); OUT then needs to differ.
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:?usage: bash scripts/profile-run.sh SCENE [AFTER] [SECONDS] [THREADS] [OUT]}"
after="${2:-10}"
seconds="${3:-120}"
threads="${4:-2}"
out="${5:-results/bench}"
vem="${VEM:-./build/vem}"
mkdir -p "$out"
tmp="runs/profile-run-$(basename "$out")"  # relative: the report's header names it; one per OUT
rm -rf "$tmp"
mkdir -p "$tmp"
# In the background SIGINT is ignored (POSIX), so the trap stops the run with SIGTERM.
"$vem" run "$scene" -o "$tmp/run" --force -j "$threads" > "$tmp/run.log" 2>&1 &
pid=$!
trap 'kill "$pid" 2> /dev/null || true; wait "$pid" 2> /dev/null || true; rm -rf "$tmp"' EXIT
progress() { tr '\r' '\n' < "$tmp/run.log" | grep -E '^ *(cycle|growth)' | sed -E 's/[[:space:]]+$//'; }
[ $((after % 10)) = 0 ] || { echo "AFTER must be a multiple of 10 (got $after)" >&2; exit 2; }
until progress | grep -qE "^cycle +$after "; do
  kill -0 "$pid" 2> /dev/null || { echo "the run ended before cycle $after:" >&2; cat "$tmp/run.log" >&2; exit 1; }
  sleep 2
done
before=$(progress | wc -l)
perf record -q -e cpu-clock -p "$pid" -o "$tmp/perf.data" -- sleep "$seconds"
file="$out/profile-run-$threads-thread$([ "$threads" = 1 ] || echo s).txt"
{
  echo "# $("$vem" --version)"
  echo "# command: $([ -n "${VEM:-}" ] && echo "VEM=$VEM ")bash scripts/profile-run.sh $scene $after $seconds $threads $out"
  echo "# profiled: $seconds s of vem run $scene -j $threads, from the end of cycle $after; progress meanwhile:"
  progress | tail -n +"$((before + 1))" | sed 's/^/#   /'
  # perf pads the symbol column to the longest name: trailing blanks and dashes go.
  perf report -i "$tmp/perf.data" --header --stdio --no-children --sort dso,symbol --percent-limit 0.3 2> /dev/null |
    sed -E 's/[[:space:]]+-[[:space:]]+-[[:space:]]*$//; s/[[:space:]]+$//'
} > "$file"
echo "written $file"
