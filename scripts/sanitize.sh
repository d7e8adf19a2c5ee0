#!/usr/bin/env bash
# The test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc), run
# through CTest; any report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O1 without debug info and without forced inlining keeps the build within CI's budget
# (stack traces still name functions; add -g locally for line numbers).
# EIGEN_MALLOC_ALREADY_ALIGNED=1: under AddressSanitizer Eigen 3.4 switches its aligned
# allocator to the hand-made one (a pointer stored before the block), while Debian's KDL and
# Ceres were built with plain malloc; a KDL solver whose destructor is inlined into a test
# then frees with the wrong scheme (heap-buffer-overflow in ~ChainFdSolver_RNE). glibc's
# malloc on x86-64 is 16-byte aligned, which is what Eigen needs without AVX, so the define
# states a fact and makes both sides agree.
flags="-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
flags="$flags -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
# What runs here: the library's unit families under the sanitizers, not the CLI's whole
# pipelines. .ci/run runs this script only with ROBOTUNE_CI_SANITIZERS=1 (29 min here,
# 26 of them its build, which CI's 90 min do not leave beside the plain build and suite).
# With the CLI families (test_cli, test_reliability, test_identification_memory: the main job
# on 3- and 6-joint robot files, 20 to 70 times slower than in the optimized build) this stage
# took 22 min of a 57 min CI, and with the identification of whole logs added the CI ran past
# its 90 min. The CLI, its pipelines and its input errors run in the plain build and, for the
# loaders, in the fuzz run (libFuzzer with AddressSanitizer and UBSan).
# The test executables built here: the model and problem files (test_model), the path
# (test_trajectory), KDL on the SCARA (test_kdl), the simulator, identification (SCARA and
# chains: regressor, base parameters, log reader, filters, log-Cholesky, consistent fit),
# tuning (the chain's exact gradient on the UR5 through the library's 6-joint job) and the
# report's captions. Not the model core's numerical tests (test_serial_chain, test_chain_kdl,
# test_chain_clik: every joint count, 12 min of compilation at -O3 here).
# The library's job on robot files is built for 6 joints only (the UR5 of test_tuning; each
# count costs about 8 CPU minutes here: chain_job_6.cpp 476 s at -O1 with ASan and UBSan).
tests="test_model;test_trajectory;test_kdl;test_simulation;test_identification;test_tuning;test_report"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DROBOTUNE_FORCE_INLINE=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DROBOTUNE_BUILD_BENCHMARKS=OFF -DROBOTUNE_BUILD_EXAMPLES=OFF "-DROBOTUNE_CHAIN_JOINT_COUNTS=6" \
  "-DROBOTUNE_TEST_EXECUTABLES=$tests" > build-asan.log
cmake --build build-asan -j2 >> build-asan.log
# Left out of the run here, each for repeating under the sanitizers what a test run here
# already covers, within CI's budget:
# - the exact gradient's ceres::Jet (about 70 times slower here): two of its tests run here
#   (ChainTuningGradient.MatchesCentralDifferencesOnTheUr5 and TakesAFifthGainInASecondPass,
#   one pass and two), while ChainGradientTuning (Ipopt and the LD_ methods on it, 274 s
#   here) and the worst-case and per-joint gradients (234 s and 85 s) run in the plain build;
# - the identification of whole logs: the log reader, the derivative filters, the
#   log-Cholesky map, the consistent fit on direct observation, the chain identification on
#   generated data and the bad-log errors run here; ConsistentIdentification's three data
#   sets and LogIdentification's held-out, renamed and Panda logs (Ceres and the regressor on
#   10^4 samples, minutes each here) run in the plain build, as does the excitation design
#   (ExcitationDesign: about 1500 evaluations of the Panda's stacked regressor).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 \
  -E "ChainGradientTuning|IsTheWorstScenarios|TakesPerJointGains|ExcitationDesign|ConsistentIdentification\.(RichData|PoorlyExcited|CoulombFriction)|LogIdentification\.(HeldOut|Renamed|Panda)"
