#!/usr/bin/env bash
# Bounded libFuzzer run of the problem-file, model-file, gains-file and CSV loaders
# (clang, ASan, UBSan).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 30)
# A crash stops with a non-zero status and leaves the input in build-fuzz/artifacts/;
# add it to tests/bad_inputs/ so that it becomes a regression test.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
cmake -S . -B build-fuzz -DROBOTUNE_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROBOTUNE_BUILD_TESTS=OFF \
  -DROBOTUNE_BUILD_BENCHMARKS=OFF -DROBOTUNE_BUILD_EXAMPLES=OFF > build-fuzz.log
cmake --build build-fuzz -j2 --target fuzz_problem fuzz_model fuzz_gains fuzz_csv fuzz_robot >> build-fuzz.log
rm -rf build-fuzz/artifacts && mkdir -p build-fuzz/artifacts  # only this run's findings
for target in problem model gains csv robot; do
  work="build-fuzz/corpus-$target"
  rm -rf "$work" && mkdir -p "$work" && cp fuzz/corpus/$target/* "$work"/
  echo "fuzz: $target for ${seconds}s" >&2
  # urdfdom 1.0 leaks its half-built tree when a malformed URDF with a joint loop fails to
  # parse (inside urdf::parseURDF, not robotune): leak detection is off for that target only.
  leaks=1
  [ "$target" = robot ] && leaks=0
  ASAN_OPTIONS=detect_leaks=$leaks ./build-fuzz/fuzz_$target "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -detect_leaks=$leaks \
    -max_len=8192 -artifact_prefix=build-fuzz/artifacts/$target- -print_final_stats=1 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss|==|SUMMARY|Done)" || true
  if ls build-fuzz/artifacts/$target-* > /dev/null 2>&1; then
    echo "fuzz: $target found a failing input: $(ls build-fuzz/artifacts/$target-*)" >&2
    exit 1
  fi
done
echo "fuzz: no crash in ${seconds}s per target"
