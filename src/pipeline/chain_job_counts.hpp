#pragma once
// Which joint counts this build instantiates the main job on a robot file for: all of 1 to
// kMaxFixedJoints, unless CMake's ROBOTUNE_CHAIN_JOINT_COUNTS lists fewer (a faster build,
// e.g. the sanitizer build of CI; it then defines ROBOTUNE_CHAIN_JOB_SUBSET and
// ROBOTUNE_CHAIN_JOB_<n> for each n listed, on chain_job_*.cpp and chain_pipeline.cpp only).

#ifdef ROBOTUNE_CHAIN_JOB_SUBSET
#define ROBOTUNE_CHAIN_JOB(n) ROBOTUNE_CHAIN_JOB_##n
#ifndef ROBOTUNE_CHAIN_JOB_1
#define ROBOTUNE_CHAIN_JOB_1 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_2
#define ROBOTUNE_CHAIN_JOB_2 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_3
#define ROBOTUNE_CHAIN_JOB_3 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_4
#define ROBOTUNE_CHAIN_JOB_4 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_5
#define ROBOTUNE_CHAIN_JOB_5 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_6
#define ROBOTUNE_CHAIN_JOB_6 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_7
#define ROBOTUNE_CHAIN_JOB_7 0
#endif
#else
#define ROBOTUNE_CHAIN_JOB(n) 1
#endif
