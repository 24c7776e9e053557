#!/usr/bin/env bash
# An A/B of two vem binaries on whole protocol runs: `vem run SCENE` on one thread with each,
# ROUNDS times, interleaved (A B, then B A, ...). The bench's states weigh the build and the
# force pass as a jammed state does; a real run spends its steps elsewhere (docs/performance.md,
# "A protocol run is not the bench's dense state"), so a change to the update shows here. Each
# run's wall time is the whole `vem run`. Writes OUT/runs.csv (round, binary, seconds) and
# OUT/ab.md (every round's B / A, their median and range, and whether both binaries' results are
# the same bits); the run folders go to runs/ab-run/ (scratch). Run by hand, never in the tests.
#   bash scripts/ab-run.sh A_VEM B_VEM ROUNDS SCENE OUT
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: bash scripts/ab-run.sh A_VEM B_VEM ROUNDS SCENE OUT"
a="${1:?$usage}"
b="${2:?$usage}"
rounds="${3:?$usage}"
scene="${4:?$usage}"
out="${5:?$usage}"
for v in "$a" "$b"; do [ -x "$v" ] || { echo "not an executable: $v" >&2; exit 2; }; done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS must be a positive integer (got $rounds)" >&2; exit 2; }
[ -f "$scene" ] || { echo "no scene file: $scene" >&2; exit 2; }
mkdir -p "$out"
work="runs/ab-run"
mkdir -p "$work"
echo "round,binary,seconds" > "$out/runs.csv"
for r in $(seq 1 "$rounds"); do
  order="a b"
  [ $((r % 2)) = 0 ] && order="b a"
  for which in $order; do
    vem="$a"
    [ "$which" = b ] && vem="$b"
    echo "round $r/$rounds: $which ($vem)" >&2
    start=$(date +%s%N)
    "$vem" run "$scene" -o "$work/$which" -j 1 -q --force > "$work/$which.log" 2>&1 ||
      { echo "vem run failed: $work/$which.log" >&2; exit 1; }
    end=$(date +%s%N)
    echo "$r,$which,$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')" >> "$out/runs.csv"
  done
done
# curve.csv without its wall_time column
results() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time") w = i } { if (w) $w = ""; print }' "$1"; }
same="no: the two binaries' runs differ"
cmp -s "$work/a/positions.bin" "$work/b/positions.bin" &&
  [ "$(results "$work/a/curve.csv" | md5sum)" = "$(results "$work/b/curve.csv" | md5sum)" ] &&
  same="yes: positions.bin and curve.csv (all but wall_time) are equal"
{
  echo "# A/B: whole runs, $rounds interleaved rounds, one thread"
  echo
  echo "- command: \`bash scripts/ab-run.sh $a $b $rounds $scene $out\`"
  echo "- A: \`$a\`: $("$a" --version | head -1)"
  echo "- B: \`$b\`: $("$b" --version | head -1)"
  echo "- machine: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) hardware threads"
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- same results: $same"
  echo
  echo "| round | A, s | B, s | B / A |"
  echo "|---|---|---|---|"
  tail -n +2 "$out/runs.csv" | awk -F, '{ t[$1, $2] = $3; if ($1 > n) n = $1 }
    END {
      for (r = 1; r <= n; r++) { q[r] = t[r, "b"] / t[r, "a"]; printf "| %d | %.2f | %.2f | %.3f |\n", r, t[r, "a"], t[r, "b"], q[r] }
      for (i = 2; i <= n; i++) { x = q[i]; for (j = i - 1; j >= 1 && q[j] > x; j--) q[j + 1] = q[j]; q[j + 1] = x }
      med = n % 2 ? q[(n + 1) / 2] : 0.5 * (q[n / 2] + q[n / 2 + 1])
      printf "\nB / A: median %.3f, min %.3f, max %.3f\n", med, q[1], q[n]
    }'
} > "$out/ab.md"
cat "$out/ab.md"
