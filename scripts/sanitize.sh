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
# The pipeline on robot files for 3 joints (the user's URDF: prismatic and fixed joints) and
# 6 (UR5, Puma): the other counts are the same code, and each costs about 4.5 CPU minutes
# under the sanitizers here (measured: chain_job_6.cpp 265 s at -O1 with ASan and UBSan). The
# Panda's 7 joints (the redundant CLIK and its null-space motion) run in the plain build: here
# its pipeline took about 150 s per test, and the build of its count 4.5 CPU minutes more.
# The test executables built here: every family but the model core's numerical tests
# (test_serial_chain, test_chain_kdl, test_chain_clik: the chain's dynamics, KDL oracle,
# CLIK and numerical IK at every joint count, 12 min of compilation at -O3 here). The same
# header code runs under the sanitizers through the CLI tests on robot files (the whole
# pipeline on 3- and 6-joint chains). The install test rebuilds an outside project
# without the sanitizer runtime, so it is left out too.
tests="test_model;test_trajectory;test_cli;test_kdl;test_simulation;test_identification;test_tuning"
tests="$tests;test_report;test_reliability;test_identification_memory"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DROBOTUNE_FORCE_INLINE=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DROBOTUNE_BUILD_BENCHMARKS=OFF -DROBOTUNE_BUILD_EXAMPLES=OFF "-DROBOTUNE_CHAIN_JOINT_COUNTS=3;6" \
  "-DROBOTUNE_TEST_EXECUTABLES=$tests" > build-asan.log
cmake --build build-asan -j2 >> build-asan.log
# Left out of the run here, each for repeating under the sanitizers (20 to 70 times slower
# than the optimized build) what a test run here already covers, within CI's budget:
# - whole pipelines on robot files: ChainRun.Ur5PickPlaceEndToEnd (plan, CLIK, the three
#   cases, identify, tune on 6 joints) and ChainRun.AUsersUrdfRunsWithNoCodeChange (3 joints,
#   prismatic and fixed) run here; ChainCommands (the separate commands), CliReport.Chain…
#   (the whole report on the UR5), CliTune.WhereRobustnessPays… (two 400-evaluation tunings
#   over 16 plants), CliBench and ChainBench (the suite), ChainRun.PlanAndClikCsvColumns
#   (150 s here), ChainModelFile.IdentifyWrites… (64 s), ChainMount's generated-scenario and
#   turned-gravity runs (26 to 75 s each; its ceiling-mounted run stays) and
#   Reliability2Interruption.CtrlCInALongSimulation… (a long simulation on purpose) do not;
# - joint counts this build lacks: ChainRun.SeedAsAChainFile… (4), ChainRun.PandaRedundant…
#   and ChainIkSetpoints.RedundantArm… (7; ChainRun.AnEightJointArm… skips itself);
# - ChainTuneInterrupted: its 3 s wait before Ctrl-C is sized for the optimized build;
# - the exact gradient's ceres::Jet (about 70 times slower here): two of its tests run here
#   (ChainTuningGradient.MatchesCentralDifferencesOnTheUr5 and TakesAFifthGainInASecondPass,
#   one pass and two), while ChainGradientTuning (Ipopt and the LD_ methods on it, 274 s
#   here) and the worst-case and per-joint gradients (234 s and 85 s) run in the plain build;
# - identification on recorded and generated logs: the log reader, the derivative filters,
#   the log-Cholesky map, the consistent fit on direct observation and the bad-log errors
#   run here; the fits of whole logs (ConsistentIdentification's three data sets,
#   LogIdentification's held-out, renamed and Panda logs, IdentifyLog's two CLI runs: Ceres
#   and the regressor on 10^4 samples, minutes each here) run in the plain build, as do the
#   excitation design's (ExcitationDesign, Excite: about 1500 evaluations of the Panda's
#   stacked regressor, on 7 joints, a count this build lacks).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 \
  -E "ChainCommands|ChainFiguresForNJoints|WhereRobustnessPays|CliBench|ChainBench|SeedAsAChainFile|ChainTuneInterrupted|ChainGradientTuning|IsTheWorstScenarios|TakesPerJointGains|PandaRedundantEndToEnd|RedundantArmAndTheTuningsOwnSource|ExcitationDesign|Excite\.|PlanAndClikCsvColumns|IdentifyWritesAModel|TuneEvaluatesEveryGeneratedScenario|AGeneratedScenarioIsThePlant|ExactModelTracksUnderTheTurnedGravity|CtrlCInALongSimulation|ConsistentIdentification\.(RichData|PoorlyExcited|CoulombFriction)|LogIdentification\.(HeldOut|Renamed|Panda)|IdentifyLog\.(AUserLog|TheGeneratedLog)"
