#!/usr/bin/env bash
# The microbenchmarks of the engine's kernels (validation/bench/micro.cpp, Google Benchmark) on
# one thread for N = 1e3 .. 1e6, and the scaling plot: nanoseconds per particle against N for
# the force kernel (Morton and random particle order), the neighbour build, the integrator and
# the CN observable. Flat lines mean linear cost. Run by hand on a quiet machine:
#   bash scripts/bench-scaling.sh [OUT]              (default results/bench)
#   bash scripts/bench-scaling.sh --plot-only [OUT]  (redraw from OUT/micro.csv)
# writes OUT/micro.json (Google Benchmark's JSON, with the machine's context and the build's
# version line), OUT/micro.csv,
# OUT/scaling.svg and OUT/scaling.png.
set -euo pipefail
cd "$(dirname "$0")/.."
plot_only=0
if [ "${1:-}" = "--plot-only" ]; then plot_only=1; shift; fi
out=${1:-results/bench}
mkdir -p "$out"
if [ $plot_only = 0 ]; then
  [ -x build/vem_microbench ] || { echo "build/vem_microbench missing: install libbenchmark-dev and rebuild" >&2; exit 2; }
  # The kernels only: BM_DividerOnEveryThread (two threads, no per-particle counters) is run on
  # its own (docs/performance.md), and Google Benchmark's CSV needs every row's counters alike.
  # The build's identity goes into micro.json's context (Google Benchmark splits it on commas).
  version=$(./build/vem --version | head -1 | tr ',' ';')
  OMP_NUM_THREADS=1 ./build/vem_microbench --benchmark_min_time=0.2 \
    --benchmark_context="vem=$version,command=bash scripts/bench-scaling.sh $out" \
    --benchmark_filter='BM_(Step|ForceKernel|NeighborBuild|Integrator|CoordinationNumber)/' \
    --benchmark_out="$out/micro.json" --benchmark_out_format=json --benchmark_format=csv > "$out/micro.csv"
fi
# name,iterations,real_time,cpu_time,time_unit,bytes_per_second,items_per_second,...
# -> one table per series: N, ns per particle (1e9 / items_per_second).
series() {  # $1: name prefix, $2: suffix after N ("" or "/0", "/1")
  awk -F, -v p="\"$1/" -v s="$2\"" 'index($1, p) == 1 && substr($1, length($1) - length(s) + 1) == s {
    n = substr($1, length(p) + 1); sub(/[\/"].*/, "", n); print n, 1e9 / $7 }' "$out/micro.csv"
}
tmp=$(mktemp -d)
# BM_ForceKernel/N/order/kind (order 1 Morton, 0 random; kind 1 half list, 0 full list),
# BM_NeighborBuild/N/kind.
series BM_ForceKernel /1/1 > "$tmp/force_morton"
series BM_ForceKernel /0/1 > "$tmp/force_random"
series BM_ForceKernel /1/0 > "$tmp/force_full"
series BM_NeighborBuild /1 > "$tmp/build"
series BM_NeighborBuild /0 > "$tmp/build_full"
series BM_Integrator "" > "$tmp/integrate"
series BM_CoordinationNumber "" > "$tmp/cn"
for term in "svg size 720,560" "pngcairo size 720,560"; do
  ext=${term%% *}; ext=${ext/pngcairo/png}
  gnuplot <<GP
set terminal $term
set output '$out/scaling.$ext'
set logscale xy
set xlabel 'particles N'
set ylabel 'ns per particle (one thread)'
set key below
set xrange [500:2e6]
set yrange [5:3000]
set title 'Kernels against N, one thread (flat = linear cost)'
plot '$tmp/force_morton' using 1:2 with linespoints title 'force kernel, half list, Morton order', \
     '$tmp/force_random' using 1:2 with linespoints title 'force kernel, half list, random order', \
     '$tmp/force_full' using 1:2 with linespoints title 'force kernel, full list, Morton order', \
     '$tmp/build' using 1:2 with linespoints title 'neighbour build, half list', \
     '$tmp/build_full' using 1:2 with linespoints title 'neighbour build, full list', \
     '$tmp/integrate' using 1:2 with linespoints title 'integrator', \
     '$tmp/cn' using 1:2 with linespoints title 'CN observable'
GP
done
rm -rf "$tmp"
echo "written $out/micro.json, micro.csv, scaling.svg and scaling.png"
