#!/usr/bin/env bash
# Where one step's time goes: `perf record -e cpu-clock` of `vem bench` (engine only, one
# repetition, both states and dampings, state preparation included, without the two copies
# stepped at once and the step part by part, which would add their one-thread steps to the
# two-thread profile) on 1 and on 2 threads. Each
# profile's shares by library and symbol go to OUT/profile-<threads>-thread(s).txt (default
# results/bench), headed by the binary's version line and perf's own header (machine, command).
# Run by hand on a quiet machine, after a Release build (bash scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/bench}"
mkdir -p "$out"
tmp="runs/profile-step"  # relative: the report's header names it
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
for t in 1 2; do
  perf record -q -e cpu-clock -o "$tmp/perf.data" -- ./build/vem bench --threads "$t" --reps 1 --ranks 0 --copies 0 --parts 0 -o "$tmp/bench" > /dev/null
  {
    echo "# $(./build/vem --version)"
    echo "# command: bash scripts/profile-step.sh $out (vem bench --threads $t --reps 1 --ranks 0 --copies 0 --parts 0)"
    # perf pads the symbol column to the longest name: trailing blanks and dashes go.
    perf report -i "$tmp/perf.data" --header --stdio --no-children --sort dso,symbol --percent-limit 0.3 2> /dev/null |
      sed -E 's/[[:space:]]+-[[:space:]]+-[[:space:]]*$//; s/[[:space:]]+$//'
  } > "$out/profile-$t-thread$([ "$t" = 1 ] || echo s).txt"
  echo "written $out/profile-$t-thread$([ "$t" = 1 ] || echo s).txt"
done
