#!/usr/bin/env bash
# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc), run
# through CTest; any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O1 without debug info and without forced inlining keeps the build within CI's budget
# (stack traces still name functions; add -g locally for line numbers).
flags="-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DROBOTUNE_FORCE_INLINE=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DROBOTUNE_BUILD_BENCHMARKS=OFF -DROBOTUNE_BUILD_EXAMPLES=OFF > build-asan.log
cmake --build build-asan -j2 >> build-asan.log
# The install test rebuilds an outside project without the sanitizer runtime: skip it here.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 -E install_and_find_package
