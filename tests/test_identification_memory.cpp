// Issue 17, bounded resources: identification memory grows linearly with the log, with a
// small constant per sample. The CLI identifies two logs, 20 000 and 80 000 samples, in
// child processes whose peak resident memory the kernel reports (wait4); the growth per
// sample must stay below the README's stated bound of 1 KB (measured 0.27 KB; before the
// streaming QR it was about 4 KB: a dense 4×13 regressor row block per sample, twice, and
// Ceres' dense Jacobian).

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace robotune {
namespace {

// A log of sinusoidal joint motion (several frequencies per joint, so every base parameter
// is excited) with torques from an arbitrary smooth law: the fit need not be good, only run.
void write_log(const std::string& path, int samples) {
  std::ofstream out(path);
  out << "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,qd1,qd2,qd3,qd4,qdd1,qdd2,qdd3,qdd4\n";
  out.precision(12);
  const double w[4] = {1.1, 1.7, 2.3, 2.9};
  for (int k = 0; k < samples; ++k) {
    const double t = k * 1e-3;
    double q[4], qd[4], qdd[4], tau[4];
    for (int i = 0; i < 4; ++i) {
      const double a = 0.3, b = 0.1, wi = w[i], w2 = 2.7 * w[i];
      q[i] = (i == 2 ? 0.6 : 0.0) + a * std::sin(wi * t) * (i == 2 ? 0.3 : 1.0) + b * std::cos(w2 * t);
      qd[i] = a * wi * std::cos(wi * t) * (i == 2 ? 0.3 : 1.0) - b * w2 * std::sin(w2 * t);
      qdd[i] = -a * wi * wi * std::sin(wi * t) * (i == 2 ? 0.3 : 1.0) - b * w2 * w2 * std::cos(w2 * t);
      tau[i] = 10 * qdd[i] + 2 * qd[i] + std::sin(3 * t + i) + (i == 2 ? -147.0 : 0.0);
    }
    out << t;
    for (double v : q) out << "," << v;
    for (double v : tau) out << "," << v;
    for (double v : qd) out << "," << v;
    for (double v : qdd) out << "," << v;
    out << "\n";
  }
}

// Runs the CLI in a child and returns its exit status and peak resident set [KB].
std::pair<int, long> run_measured(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), usage.ru_maxrss};
}

TEST(IdentificationMemory, GrowsByLessThanOneKilobytePerSample) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's allocator pads every block and keeps freed memory in a quarantine of
  // up to 256 MB, so the peak resident set no longer measures what the program keeps.
  GTEST_SKIP() << "peak memory is not meaningful under AddressSanitizer";
#endif
  const std::string dir = ::testing::TempDir() + "robotune_idmem_" + std::to_string(::getpid());
  const int small = 20000, large = 80000;
  write_log(dir + "_small.csv", small);
  write_log(dir + "_large.csv", large);
  const auto a = run_measured({testing::cli(), "identify", "--no-closed-loop", "--data",
                               dir + "_small.csv", "--out", dir + "_a"});
  const auto b = run_measured({testing::cli(), "identify", "--no-closed-loop", "--data",
                               dir + "_large.csv", "--out", dir + "_b"});
  ASSERT_EQ(a.first, 0);
  ASSERT_EQ(b.first, 0);
  const double per_sample_kb = static_cast<double>(b.second - a.second) / (large - small);
  EXPECT_LT(per_sample_kb, 1.0) << "peak RSS " << a.second << " KB → " << b.second << " KB";
  std::remove((dir + "_small.csv").c_str());
  std::remove((dir + "_large.csv").c_str());
}

}  // namespace
}  // namespace robotune
