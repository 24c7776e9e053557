#!/usr/bin/env bash
# The force pass's divider loop at each vector width this CPU runs (BM_ContactScales in
# validation/bench/micro.cpp: 256 contacts in cache, scalar, SSE2, AVX2, AVX-512), five
# repetitions; writes OUT/contact-scales.json (default results/bench) with the build's identity in
# its context. Run by hand, never in the tests.
#   bash scripts/bench-contact-scales.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/bench}
mkdir -p "$out"
[ -x build/vem_microbench ] || { echo "build/vem_microbench missing: install libbenchmark-dev and rebuild" >&2; exit 2; }
# Google Benchmark splits the context on commas.
version=$(./build/vem --version | head -1 | tr ',' ';')
OMP_NUM_THREADS=1 ./build/vem_microbench --benchmark_filter='BM_ContactScales/' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true \
  --benchmark_context="vem=$version,command=bash scripts/bench-contact-scales.sh $out" \
  --benchmark_out="$out/contact-scales.json" --benchmark_out_format=json
