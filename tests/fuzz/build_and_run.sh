#!/usr/bin/env bash
# Builds the libFuzzer target for the scene parser with clang++ (-fsanitize=fuzzer,address,
# undefined) straight from the sources it needs, and runs it for a bounded time on a copy of the
# seed corpus (tests/fuzz/corpus/, in the repository; what the run adds stays in the work folder).
#   bash tests/fuzz/build_and_run.sh [SECONDS=60] [WORK_DIR=build-fuzz]
# Exit: 0 no finding; 1 a finding (the crashing input is in WORK_DIR/artifacts/); 77 skipped
# (no clang++ or no libFuzzer runtime: apt-get install clang libclang-rt-14-dev).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${1:-60}"
work="${2:-$root/build-fuzz}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"

CXX="${FUZZ_CXX:-$(command -v clang++ || true)}"
if [ -z "$CXX" ]; then
  echo "fuzz: SKIPPED: clang++ not found (apt-get install clang libclang-rt-14-dev)"
  exit 77
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    "$CXX" -x c++ -fsanitize=fuzzer - -o "$work/probe" > "$work/probe.log" 2>&1; then
  echo "fuzz: SKIPPED: $CXX cannot link -fsanitize=fuzzer (the libFuzzer runtime: apt-get install libclang-rt-14-dev)"
  sed 's/^/  /' "$work/probe.log" | head -5
  exit 77
fi

bin="$work/fuzz_scene"
sources=("$here/fuzz_scene.cpp" "$root/engine/vem/json_reader.cpp" "$root/engine/vem/scene.cpp"
         "$root/engine/vem/scene_json.cpp" "$root/engine/dem/inertia.cpp" "$root/engine/dem/stepper.cpp" "$root/engine/dem/fire.cpp"
         "$root/engine/dem/neighbor_list.cpp" "$root/engine/dem/spatial_order.cpp" "$root/engine/dem/contact_scales.cpp"
         "$root/engine/dem/vector_width.cpp")
# Rebuild only when a source or header changed.
stamp="$(cat "${sources[@]}" "$root"/engine/vem/*.hpp "$root"/engine/dem/*.hpp "$0" | sha1sum | cut -c1-16)"
if [ ! -x "$bin" ] || [ "$(cat "$bin.stamp" 2>/dev/null)" != "$stamp" ]; then
  echo "fuzz: building $bin with $CXX"
  "$CXX" -std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined \
    -fno-sanitize-recover=undefined -I"$root/engine" -I"$root/engine/vem" "${sources[@]}" -o "$bin"
  echo "$stamp" > "$bin.stamp"
fi

rm -rf "$work/corpus" "$work/artifacts"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$here"/corpus/* "$work/corpus/"
echo "fuzz: running $seconds s on $(ls "$here/corpus" | wc -l) seed inputs"
set +e
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -dict="$here/scene.dict" \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/corpus" > "$work/fuzz.log" 2>&1
rc=$?
set -e
tail -n 25 "$work/fuzz.log"
if [ $rc -ne 0 ]; then
  echo "fuzz: FINDING (exit $rc); inputs in $work/artifacts/:"
  ls -l "$work/artifacts/"
  exit 1
fi
echo "fuzz: no finding in $seconds s; corpus grew from $(ls "$here/corpus" | wc -l) to $(ls "$work/corpus" | wc -l) inputs"
exit 0
