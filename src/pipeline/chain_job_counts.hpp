#pragma once
// Which joint counts this build instantiates the main job on a robot file for: 1 to 8 by
// default; CMake's ROBOTUNE_CHAIN_JOINT_COUNTS may list fewer (a faster build, e.g. the
// sanitizer build of CI) or more, up to kMaxChainJobJoints (it then defines
// ROBOTUNE_CHAIN_JOB_SUBSET and ROBOTUNE_CHAIN_JOB_<n> for each n listed, on chain_job_*.cpp
// and chain_pipeline.cpp only).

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
#ifndef ROBOTUNE_CHAIN_JOB_8
#define ROBOTUNE_CHAIN_JOB_8 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_9
#define ROBOTUNE_CHAIN_JOB_9 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_10
#define ROBOTUNE_CHAIN_JOB_10 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_11
#define ROBOTUNE_CHAIN_JOB_11 0
#endif
#ifndef ROBOTUNE_CHAIN_JOB_12
#define ROBOTUNE_CHAIN_JOB_12 0
#endif
#else
#define ROBOTUNE_CHAIN_JOB(n) ((n) <= 8)
#endif
