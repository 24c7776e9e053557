#!/usr/bin/env bash
# An A/B of two vem binaries on a shared, noisy machine: `vem bench` of each, ROUNDS times,
# interleaved (A B, then B A, ...), with the same options. The machine's speed moves by up to
# 1.6x between minutes, so a median over all of A's runs against one over B's says little; the
# ratio B/A within one round (the same minutes) says more. Writes OUT/round-R/{a,b}/ (each
# bench's own tables) and OUT/ab.md: per code, state, damping and threads, every round's median
# for A and B, the ratios B/A, and their median and range. Run by hand, never in the tests.
#   bash scripts/ab-bench.sh A_VEM B_VEM ROUNDS OUT [vem bench options, e.g. --threads 1 --ranks 0]
# Copy a binary before rebuilding (cp build/vem runs/vem-old) to keep it as A. When both binaries
# read --states, A prepares the states once and both time those (OUT/states.bin).
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: bash scripts/ab-bench.sh A_VEM B_VEM ROUNDS OUT [vem bench options]"
a="${1:?$usage}"
b="${2:?$usage}"
rounds="${3:?$usage}"
out="${4:?$usage}"
shift 4
for v in "$a" "$b"; do [ -x "$v" ] || { echo "not an executable: $v" >&2; exit 2; }; done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "ROUNDS must be a positive integer (got $rounds)" >&2; exit 2; }
mkdir -p "$out"
# The same states for both, when both binaries can read them (--states, since the state files):
# A prepares them once. Otherwise each prepares its own, whose bits differ with the engine.
states=()
states_note="each binary prepared its own (one of them has no --states)"
if "$a" bench --help 2>&1 | grep -q -- --states && "$b" bench --help 2>&1 | grep -q -- --states; then
  "$a" bench "$@" --save-states "$out/states.bin" > "$out/states.log" 2>&1 ||
    { echo "vem bench --save-states failed: $out/states.log" >&2; exit 1; }
  states=(--states "$out/states.bin")
  states_note="both timed the same states, prepared once by A (\`$out/states.bin\`)"
fi
for r in $(seq 1 "$rounds"); do
  order="a b"
  [ $((r % 2)) = 0 ] && order="b a"
  for which in $order; do
    vem="$a"
    [ "$which" = b ] && vem="$b"
    echo "round $r/$rounds: $which ($vem)" >&2
    mkdir -p "$out/round-$r"
    "$vem" bench "$@" "${states[@]}" -o "$out/round-$r/$which" > "$out/round-$r/$which.log" 2>&1 ||
      { echo "vem bench failed: $out/round-$r/$which.log" >&2; exit 1; }
  done
done
{
  echo "# A/B: vem bench, $rounds interleaved rounds"
  echo
  echo "- command: \`bash scripts/ab-bench.sh $a $b $rounds $out $*\`"
  echo "- A: \`$a\`: $("$a" --version | head -1)"
  echo "- B: \`$b\`: $("$b" --version | head -1)"
  echo "- machine: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) hardware threads"
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- states: $states_note"
  echo "- each round: A then B (odd rounds) or B then A (even rounds); M particle-steps/s, the median of each bench's repetitions"
  echo
  echo "| code | state | damping | threads | A by round | B by round | B / A by round | median B / A | min - max |"
  echo "|---|---|---|---|---|---|---|---|---|"
  # engine.csv: code,state,damping,threads,median,...
  for r in $(seq 1 "$rounds"); do
    for which in a b; do
      tail -n +2 "$out/round-$r/$which/engine.csv" | awk -F, -v r="$r" -v w="$which" '{ print $1 "|" $2 "|" $3 "|" $4 "\t" r "\t" w "\t" $5 }'
    done
  done | sort -t$'\t' -k1,1 -k2,2n -s | awk -F'\t' '
    function sortv(arr, n,   i, j, t) { for (i = 2; i <= n; i++) { t = arr[i]; for (j = i - 1; j >= 1 && arr[j] > t; j--) arr[j + 1] = arr[j]; arr[j + 1] = t } }
    function flush(   i, n, list_a, list_b, list_r, rs, med) {
      if (key == "") return
      n = 0; list_a = ""; list_b = ""; list_r = ""
      for (i = 1; i <= maxr; i++) {
        if (!((i, "a") in v) || !((i, "b") in v)) continue
        n++; rs[n] = v[i, "b"] / v[i, "a"]
        list_a = list_a (n > 1 ? ", " : "") sprintf("%.2f", v[i, "a"] / 1e6)
        list_b = list_b (n > 1 ? ", " : "") sprintf("%.2f", v[i, "b"] / 1e6)
        list_r = list_r (n > 1 ? ", " : "") sprintf("%.3f", rs[n])
      }
      if (n == 0) return
      sortv(rs, n)
      med = n % 2 ? rs[(n + 1) / 2] : 0.5 * (rs[n / 2] + rs[n / 2 + 1])
      gsub(/\|/, " | ", key)
      printf "| %s | %s | %s | %s | %.3f | %.3f - %.3f |\n", key, list_a, list_b, list_r, med, rs[1], rs[n]
      delete v
    }
    { if ($1 != key) { flush(); key = $1; maxr = 0 } v[$2, $3] = $4; if ($2 > maxr) maxr = $2 }
    END { flush() }'
} > "$out/ab.md"
cat "$out/ab.md"
