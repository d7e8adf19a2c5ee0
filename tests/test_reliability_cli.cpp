// Issue 17: one test per reliability class (1 bounded resources, 2 interruption,
// 3 transactional outputs, 4 exit status, 5 readable outputs, 6 messages), each built on
// the review's reproductions (../shared/reviews/reliability-2026-12-15.md) and written so
// that it fails on the code before the fix. Problems are small files written here.

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sys/file.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/child_process.hpp"
#include "support/run_command.hpp"

namespace robotune {
namespace {

namespace fs = std::filesystem;
using testing::cli;
using testing::read_text;
using testing::run_command;

const std::string kSeed = ROBOTUNE_SOURCE_DIR "/problems/scara_seed.yaml";
const std::string kModel = ROBOTUNE_SOURCE_DIR "/problems/models/scara_identified.yaml";

// A fresh folder for one test.
std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "robotune_rel_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

#ifdef __SANITIZE_ADDRESS__
// ASan reserves terabytes of address space: no memory cap, and slower code.
constexpr double kSlow = 4.0;
std::string capped(const std::string& command) { return "timeout 30 " + command; }
#else
constexpr double kSlow = 1.0;
// Memory cap for commands that, before the fix, read /dev/zero until memory ran out.
std::string capped(const std::string& command) {
  return "sh -c 'ulimit -v 3000000; timeout 30 " + command + "'";
}
#endif

double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- 1. Bounded resources -------------------------------------------------------------

TEST(Reliability1Resources, SpecialFoldersAndOversizedInputsAreRefusedAtOnce) {
  const std::string d = fresh("special");
  ASSERT_EQ(::mkfifo((d + "/p.yaml").c_str(), 0644), 0);
  const std::string gains_zero = write(d + "/gz.yaml", "problem: \"/dev/zero\"\ncontroller: robust\n"
                                                       "gains: {kp: 100, kd: 20}\n");
  const std::string ext_zero = write(d + "/ez.yaml", "extends: /dev/zero\n");
  fs::create_directories(d + "/folder.csv");
  // 17 MiB, over the 16 MiB limit of YAML inputs (kMaxYamlFileBytes).
  { std::ofstream big(d + "/big.yaml"); big << "name: big\n" << std::string(17u << 20, '#') << "\n"; }
  struct Case { std::string command, message; };
  const std::vector<Case> cases{
      {cli() + " plan --problem " + d + "/p.yaml --out " + d + "/o", "not a regular file"},
      {cli() + " identify --data " + d + "/p.yaml --out " + d + "/o", "not a regular file"},
      {cli() + " plan --problem /dev/zero --out " + d + "/o", "not a regular file"},
      {cli() + " model --q 0,0,0.5,0 --model /dev/zero", "not a regular file"},
      {cli() + " identify --no-closed-loop --data /dev/zero --out " + d + "/o", "not a regular file"},
      {cli() + " plan --problem " + ext_zero + " --out " + d + "/o", "not a regular file"},
      {cli() + " simulate --gains " + gains_zero + " --out " + d + "/o", "not a regular file"},
      {cli() + " identify --data " + d + "/folder.csv --out " + d + "/o", "is a folder"},
      {cli() + " simulate --gains " + d + "/folder.csv --out " + d + "/o", "is a folder"},
      {cli() + " plan --problem " + d + "/big.yaml --out " + d + "/o", "the limit is 16 MiB"},
  };
  for (const Case& c : cases) {
    double t = 0;
    testing::CommandResult r;
    t = seconds_of([&] { r = run_command(capped(c.command)); });
    EXPECT_EQ(r.status, 2) << c.command << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.command << "\n" << r.err;
    EXPECT_LT(t, 10.0 * kSlow) << c.command;  // refused at once, not after reading gigabytes
  }
}

TEST(Reliability1Resources, IntegratorTolerancesHaveAFloor) {
  const std::string d = fresh("tol");
  const std::string p = write(d + "/tol.yaml", "extends: " + kSeed +
                                                   "\nsimulation: {integrator: dopri5, rel_tol: 1e-300, abs_tol: 1e-300}\n");
  const auto r = run_command("timeout 30 " + cli() + " simulate --controller robust --problem " + p +
                             " --out " + d + "/o");
  EXPECT_EQ(r.status, 2) << r.err;  // before: never finished (killed by timeout: 124)
  EXPECT_NE(r.err.find("rel_tol = '1e-300': must be >= 1e-13"), std::string::npos) << r.err;
}

TEST(Reliability1Resources, PlanIsLinearInTheWaypoints) {
  // 2000 waypoints and 4001 samples: 28.5 s before (O(samples × waypoints²)); the bound of
  // 5 s leaves a factor of ~50 over what the linear plan takes on this machine.
  const std::string d = fresh("plan_linear");
  std::ostringstream y;
  y << "extends: " << kSeed << "\ntrajectory:\n  anticipation: 0.0\n  duration: 100.0\n"
    << "  sample_step: 0.025\n  waypoints:\n";
  for (int j = 0; j < 2000; ++j)
    y << "    - {p: [" << (j % 2 ? 0.55 : 0.45) << ", -0.6, 0.3], t: " << 0.05 * j << "}\n";
  const std::string p = write(d + "/wp.yaml", y.str());
  testing::CommandResult r;
  const double t = seconds_of([&] {
    r = run_command("timeout 60 " + cli() + " plan --json --problem " + p + " --out " + d + "/o");
  });
  ASSERT_EQ(r.status, 0) << r.err;
  // Linear in waypoints: 0.69 s measured for this plan; the quadratic planner took 28.5 s.
  EXPECT_LT(t, 5.0 * kSlow);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["closest_approach"].size(), 2000u);
  // Every waypoint is passed exactly (anticipation 0: the path stops at each one).
  // (1e-9 m: the round-off of evaluating the path at the waypoint's time.)
  for (const auto& c : j["closest_approach"]) EXPECT_LT(c.get<double>(), 1e-9);
}

TEST(Reliability1Resources, ExtendsChainsAreParsedOncePerFile) {
  // A 2 MB base under a chain of 8 files: parsed 2^8 times before (36.7 s for 5 MB).
  const std::string d = fresh("chain");
  write(d + "/c8.yaml", "extends: " + kSeed + "\n" + std::string(2u << 20, '#') + "\n");
  for (int i = 7; i >= 1; --i)
    write(d + "/c" + std::to_string(i) + ".yaml",
          "extends: c" + std::to_string(i + 1) + ".yaml\nname: c" + std::to_string(i) + "\n");
  testing::CommandResult one, chain;
  const double t1 = seconds_of([&] { one = run_command(cli() + " plan --problem " + d + "/c8.yaml --out " + d + "/o1"); });
  const double t8 = seconds_of([&] { chain = run_command("timeout 60 " + cli() + " plan --problem " + d + "/c1.yaml --out " + d + "/o8"); });
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(chain.status, 0) << chain.err;
  // Linear: the chain reads each file once (the 2 MB base dominates); 3× + 1 s of slack.
  EXPECT_LT(t8, 3.0 * t1 + 1.0) << "one level " << t1 << " s, eight levels " << t8 << " s";
}

// ---- 2. Interruption ------------------------------------------------------------------

// A seed variant whose baseline simulations take seconds.
std::string long_problem(const std::string& d) {
  return write(d + "/long.yaml", "extends: " + kSeed + "\nsimulation: {duration: 300.0}\n"
                                 "trajectory: {duration: 300.0}\n");
}

TEST(Reliability2Interruption, SigtermDuringTheBaselineSimulationsIsHandledAtOnce) {
  const std::string d = fresh("sigterm");
  const std::string p = long_problem(d);
  testing::ChildProcess child({cli(), "tune", "--progress", "--problem", p, "--out", d + "/o"});
  ::usleep(700000);  // the handler is installed first thing in main(); this lands in the baseline
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(child.pid(), SIGTERM), 0);
  const int status = child.wait_exit(20);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status) << "\n" << child.stderr_text();
  EXPECT_EQ(WEXITSTATUS(status), 130) << child.stderr_text();
  EXPECT_NE(child.stderr_text().find("SIGTERM"), std::string::npos) << child.stderr_text();
  // The simulator polls the stop flag at every step: ~0.1 s on an idle machine; 5 s is
  // the bound on this shared 2-core machine under a full parallel build (4.9 s seen once).
  EXPECT_LT(t, 5.0 * kSlow);
  EXPECT_FALSE(fs::exists(d + "/o/gains.yaml"));
}

TEST(Reliability2Interruption, CtrlCInALongSimulationKeepsThePreviousLog) {
  const std::string d = fresh("sigint_sim");
  const std::string p = long_problem(d);
  fs::create_directories(d + "/o");
  write(d + "/o/log.csv", "previous\n");
  testing::ChildProcess child({cli(), "simulate", "--controller", "robust", "--problem", p, "--out", d + "/o"});
  ::usleep(700000);
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(20);
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << child.stderr_text();
  EXPECT_EQ(read_text(d + "/o/log.csv"), "previous\n");
  for (const auto& e : fs::recursive_directory_iterator(d + "/o"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// excite's optimizer polls the stop flag at every evaluation (it did not: only a second
// signal ended it): exit 130, the previous design kept, no staging folder left.
TEST(Reliability2Interruption, CtrlCDuringExciteStopsItAndKeepsThePreviousDesign) {
  const std::string d = fresh("sigint_excite");
  fs::create_directories(d + "/o");
  write(d + "/o/excitation.yaml", "previous\n");
  testing::ChildProcess child({cli(), "excite", "--problem", ROBOTUNE_SOURCE_DIR "/problems/panda_redundant.yaml",
                               "--max-evals", "1000000", "--out", d + "/o"});
  // The output folder opens (its staging folder appears) just before the design: then the
  // random draws take milliseconds, and the search is under way.
  auto staging = [&] {
    for (const auto& e : fs::directory_iterator(d + "/o"))
      if (e.path().filename().string().rfind(".robotune-staging", 0) == 0) return true;
    return false;
  };
  for (int k = 0; k < 600 && !staging(); ++k) ::usleep(50000);
  ASSERT_TRUE(staging()) << "excite did not open its output folder in 30 s\n" << child.stderr_text();
  ::usleep(500000);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(60);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status) << "\n" << child.stderr_text();
  EXPECT_EQ(WEXITSTATUS(status), 130) << child.stderr_text();
  EXPECT_NE(child.stderr_text().find("SIGINT"), std::string::npos) << child.stderr_text();
  EXPECT_LT(t, 5.0 * kSlow);  // one evaluation is about a millisecond
  EXPECT_EQ(read_text(d + "/o/excitation.yaml"), "previous\n");
  EXPECT_FALSE(fs::exists(d + "/o/excitation.csv"));
  for (const auto& e : fs::directory_iterator(d + "/o"))
    EXPECT_EQ(e.path().filename().string().find(".robotune-staging"), std::string::npos) << e.path();
}

TEST(Reliability2Interruption, AnInterruptedBenchSaysSoInItsReport) {
  const std::string d = fresh("bench_int");
  testing::ChildProcess child({cli(), "bench", "--problems", ROBOTUNE_SOURCE_DIR "/problems",
                               "--optimizers", "GN_ISRES", "--max-evals", "100000", "--no-figure",
                               "--out", d + "/o"});
  ::usleep(1500000);
  ASSERT_EQ(::kill(child.pid(), SIGINT), 0);
  const int status = child.wait_exit(30);
  ASSERT_TRUE(WIFEXITED(status)) << "died by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << child.stderr_text();
  EXPECT_NE(read_text(d + "/o/bench.md").find("INCOMPLETE: interrupted by SIGINT"), std::string::npos);
}

// ---- 3. Transactional outputs ---------------------------------------------------------

TEST(Reliability3Outputs, AFailedRunLeavesThePreviousOutputsUntouched) {
  const std::string d = fresh("failed_run");
  ASSERT_EQ(run_command(cli() + " simulate --controller robust --out " + d + "/o").status, 0);
  const std::string before = read_text(d + "/o/log.csv");
  ASSERT_GT(before.size(), 100000u);
  write(d + "/g.yaml", "extends: " + kSeed + "\nrobot: {parameters: {g0: 1e300}}\n");
  const auto r = run_command(cli() + " simulate --controller robust --problem " + d + "/g.yaml --out " + d + "/o");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(read_text(d + "/o/log.csv"), before);
}

TEST(Reliability3Outputs, StaleFilesOfTheSameCommandAreRemoved) {
  const std::string d = fresh("stale");
  ASSERT_EQ(run_command(cli() + " tune --max-evals 3 --sweep 3 --out " + d + "/o").status, 0);
  ASSERT_TRUE(fs::exists(d + "/o/sweep.csv"));
  ASSERT_EQ(run_command(cli() + " tune --max-evals 3 --optimizer LN_COBYLA --free kp --out " + d + "/o").status, 0);
  EXPECT_TRUE(fs::exists(d + "/o/gains.yaml"));
  EXPECT_FALSE(fs::exists(d + "/o/sweep.csv"));  // the first run's sweeps are not this run's
}

// identify's generated data (data.csv) read back by an identify into the same folder: the
// second run does not write data.csv, but it read it, so it is not removed as stale.
TEST(Reliability3Outputs, AnInputIsNeverRemovedAsAStaleOutput) {
  const std::string d = fresh("stale_input");
  ASSERT_EQ(run_command(cli() + " identify --out " + d + "/o").status, 0);
  const std::string log = read_text(d + "/o/data.csv");
  ASSERT_GT(log.size(), 1000u);
  const auto r = run_command(cli() + " identify --data " + d + "/o/data.csv --out " + d + "/o");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_text(d + "/o/data.csv"), log);
  // Read through another path to it, too.
  ASSERT_EQ(run_command(cli() + " identify --out " + d + "/o").status, 0);
  ASSERT_EQ(run_command(cli() + " identify --data " + d + "/o/../o/./data.csv --out " + d + "/o").status, 0);
  EXPECT_EQ(read_text(d + "/o/data.csv"), log);
}

TEST(Reliability3Outputs, ConcurrentRunsIntoOneFolderAreRefused) {
  const std::string d = fresh("lock");
  ASSERT_EQ(run_command(cli() + " plan --out " + d + "/o").status, 0);
  const int fd = ::open((d + "/o/.robotune.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0) << "no lock file";
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running robotune holds it
  const auto r = run_command(cli() + " plan --out " + d + "/o");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("another robotune run"), std::string::npos) << r.err;
  ::close(fd);
  EXPECT_EQ(run_command(cli() + " plan --out " + d + "/o").status, 0);
}

TEST(Reliability3Outputs, AnUnusableOutIsRefusedBeforeTheWork) {
  const std::string d = fresh("out_unusable");
  write(d + "/file", "x");
  testing::CommandResult r;
  const double t = seconds_of([&] {
    r = run_command("timeout 60 " + cli() + " tune --optimizer GN_ISRES --max-evals 100000 --out " + d + "/file/sub");
  });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_LT(t, 5.0 * kSlow);  // before: the whole tuning first
}

TEST(Reliability3Outputs, LeftoversOfAKilledRunAreRemovedAndNotTakenForOutputs) {
  const std::string d = fresh("leftovers");
  fs::create_directories(d + "/o/.robotune-staging.99999");
  write(d + "/o/.robotune-staging.99999/plan.csv", "partial");
  write(d + "/o/log.csv.tmp.99999", "partial");
  ASSERT_EQ(run_command(cli() + " plan --out " + d + "/o").status, 0);
  EXPECT_TRUE(fs::exists(d + "/o/plan.csv"));
  EXPECT_FALSE(fs::exists(d + "/o/.robotune-staging.99999"));
  EXPECT_FALSE(fs::exists(d + "/o/log.csv.tmp.99999"));
}

// ---- 4. Exit status -------------------------------------------------------------------

TEST(Reliability4ExitStatus, FailuresExitOneAndRecordedLimitsDoNot) {
  const std::string d = fresh("exit");
  const std::string clik = write(d + "/clik.yaml", "extends: " + kSeed + "\nclik: {kp: 1e12, kd: 1e9}\n");
  const std::string huge = write(d + "/huge.yaml", "extends: " + kSeed + "\nrobot: {parameters: {g0: 1e300}}\n");
  const std::string gains = write(d + "/gains.yaml", "problem: \"<seed>\"\ncontroller: robust\n"
                                  "gains: {kp: [1e308, 100, 100, 100], kd: 20, rho: 1, eps: 0.1}\n");
  struct Case { std::string command; int status; };
  const std::vector<Case> cases{
      {cli() + " clik --problem " + clik + " --json --out " + d + "/o1", 1},
      {cli() + " simulate --problem " + huge + " --out " + d + "/o2", 1},
      {cli() + " simulate --eps 1e-300 --out " + d + "/o3", 1},
      {cli() + " simulate --gains " + gains + " --out " + d + "/o4", 1},
      {cli() + " model --q 0,0,0.5,0 --qd 1e200,1e200,1e200,1e200", 1},
      {cli() + " model --q 0,0,0.5,0 --payload 1e308", 1},
      {"sh -c '" + cli() + " model --q 0,0,0.5,0 > /dev/full'", 1},
      {"sh -c '" + cli() + " ik --x 0.5,-0.6,0.5,0 > /dev/full'", 1},
      // The seed records its joint-limit excursions (on_joint_limit: record): success.
      {cli() + " simulate --out " + d + "/o5", 0},
  };
  for (const Case& c : cases) {
    const auto r = run_command(c.command);
    EXPECT_EQ(r.status, c.status) << c.command << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(d + "/o1/clik.csv"));  // a diverged CLIK writes nothing
}

TEST(Reliability4ExitStatus, AnIdentifiedModelItsOwnLoaderRejectsIsAFailure) {
  const std::string d = fresh("identify_bad");
  const auto r = run_command(cli() + " identify --no-closed-loop --noise-q 0.5 --out " + d + "/o");
  if (r.status == 0) {  // then the model must load as a controller model
    const auto s = run_command(cli() + " simulate --controller robust --model " + d +
                               "/o/identified.yaml --out " + d + "/o2");
    EXPECT_NE(s.status, 2) << "identify wrote a model its loader rejects:\n" << s.err;
  } else {
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_FALSE(fs::exists(d + "/o/identified.yaml"));
  }
}

// ---- 5. Files the toolbox writes are files it can read ----------------------------------

TEST(Reliability5Readable, GainsFilesQuoteTheirStringsAndNameTheirProblem) {
  const std::string d = fresh("weird");
  fs::create_directories(d + "/a");
  fs::create_directories(d + "/b");
  const std::string name = "we\"ird\\back,slash.yaml";
  fs::copy_file(kSeed, d + "/a/" + name);
  const auto t = run_command("cd " + d + "/a && " + cli() + " tune --max-evals 3 --json --problem '" +
                             name + "' --out ../g");
  ASSERT_EQ(t.status, 0) << t.err;
  const double tuned = nlohmann::json::parse(t.out)["tuned_cost"];
  // From another folder, the gains file still finds its problem (relative to itself).
  const auto s = run_command("cd " + d + "/b && " + cli() + " simulate --gains ../g/gains.yaml --json");
  ASSERT_EQ(s.status, 0) << s.err;
  // Deterministic objective; 1e-9 relative covers the gains file's 17-digit round trip.
  EXPECT_NEAR(nlohmann::json::parse(s.out)["cost"].get<double>(), tuned, 1e-9 * tuned);
  // Another problem under --problem, or the same file edited, is refused by its hash.
  const auto other = run_command(cli() + " simulate --gains " + d + "/g/gains.yaml --problem " +
                                 ROBOTUNE_SOURCE_DIR "/problems/tune_robust_noisy.yaml");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("not the same problem"), std::string::npos) << other.err;
  std::ofstream(d + "/a/" + name, std::ios::app) << "# edited\n";
  EXPECT_EQ(run_command(cli() + " simulate --gains " + d + "/g/gains.yaml").status, 2);
}

// RFC 4180 fields of one line (quotes, doubled quotes).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') { out.back() += '"'; ++i; }
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') quoted = true;
    else if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

TEST(Reliability5Readable, BenchCsvEscapesItsFields) {
  const std::string d = fresh("bench_csv");
  fs::create_directories(d + "/p");
  fs::copy_file(kSeed, d + "/p/a,b.yaml");
  const auto r = run_command(cli() + " bench --problems " + d + "/p --optimizers LN_BOBYQA --starts 1 "
                             "--max-evals 3 --no-figure --out " + d + "/o");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream csv(d + "/o/bench.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(csv_fields(row).size(), csv_fields(header).size()) << row;
  EXPECT_EQ(csv_fields(row)[0], "a,b");
}

// ---- 6. Messages ----------------------------------------------------------------------

struct MessageCase {
  std::string command;
  int status;
  std::string message;
};

void expect_messages(const std::vector<MessageCase>& cases) {
  for (const MessageCase& c : cases) {
    const auto r = run_command(c.command);
    EXPECT_EQ(r.status, c.status) << c.command << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.command << "\nstderr: " << r.err;
  }
}

TEST(Reliability6Messages, ExtendsKeepsFilesLinesDuplicatesAndAliases) {
  const std::string d = fresh("extends_msg");
  write(d + "/badline.yaml", "# a derived problem\nname: bad\nextends: " + kSeed +
                                 "\nrobot:\n  parameters:\n    ml1: -5\n");
  write(d + "/unknown.yaml", "extends: " + kSeed + "\nname: u\n\nrobot:\n  parametrs: {}\n");
  write(d + "/dup.yaml", "extends: " + kSeed + "\nrobot:\n  parameters:\n    ml1: 1\n    ml1: 2\n");
  write(d + "/base.yaml", "extends: " + kSeed + "\nplant: &pl {payload: 5.0}\ncontroller_model: *pl\n");
  write(d + "/derived.yaml", "extends: base.yaml\ncontroller_model: {payload: 0.0}\n");
  expect_messages({
      {cli() + " plan --problem " + d + "/badline.yaml --out " + d + "/o", 2, "badline.yaml:6:"},
      {cli() + " plan --problem " + d + "/unknown.yaml --out " + d + "/o", 2, "unknown.yaml:5:"},
      {cli() + " plan --problem " + d + "/dup.yaml --out " + d + "/o", 2, "duplicate key 'robot.parameters.ml1'"},
  });
  // The override of controller_model does not write through the alias into plant: the
  // plant keeps its 5 kg, g3 = -(ml3 + ml4 + 5) g0 = -147.15 N with the seed's masses
  // (-98.1 N, the payload lost, before the fix).
  const auto r = run_command(cli() + " model --q 0,0,0.5,0 --problem " + d + "/derived.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["g"][2].get<double>(), -147.15, 1e-9);  // printed with 17 digits: round-off
}

TEST(Reliability6Messages, LimitsSectionsFoldersAndOptionsAreNamed) {
  const std::string d = fresh("messages");
  auto seed_with = [&](const std::string& name, const std::string& extra) {
    return write(d + "/" + name, "extends: " + kSeed + "\n" + extra);
  };
  std::string nokin = read_text(kModel);
  nokin = std::regex_replace(nokin, std::regex("kinematics:[^\n]*\n"), "");
  write(d + "/no_kin.yaml", nokin);
  std::string neg = std::regex_replace(read_text(kModel), std::regex("F33: [^\n]*"), "F33: -1000");
  write(d + "/neg_f.yaml", neg);
  write(d + "/deep.yaml", "name: " + std::string(100000, '[') + std::string(100000, ']') + "\n");
  fs::create_directories(d + "/dir.yaml");
  const std::string o = " --out " + d + "/o";
  expect_messages({
      {cli() + " model --q 0,0,0.5,0 --model " + d + "/no_kin.yaml", 2, "kinematics: missing section"},
      {cli() + " model --q 0,0,0.5,0 --model " + d + "/dir.yaml", 2, "is a folder"},
      {cli() + " simulate --controller robust --model " + d + "/neg_f.yaml" + o, 2, "F33 = '-1000': viscous friction"},
      {cli() + " plan --problem " + seed_with("seed4e9.yaml", "simulation: {seed: 4000000000}\n") + o, 2, "-1e9 to 1e9"},
      {cli() + " plan --problem " + d + "/deep.yaml" + o, 2, "nesting deeper than 64"},
      {cli() + " plan --problem " + seed_with("two.yaml", "name: one\n---\nname: two\n") + o, 2, "second YAML document"},
      {cli() + " plan --problem " + seed_with("step.yaml", "simulation:\n  step: 10\n") + o, 2, "step.yaml:3:"},
      {cli() + " plan --problem " + seed_with("late.yaml", "trajectory:\n  waypoints:\n"
                                               "    - {p: [0.0, -0.8, 0.0], t: 0.0}\n"
                                               "    - {p: [0.8, 0.0, 0.0], t: 40.0}\n") + o, 2, "after trajectory.duration"},
      {cli() + " tune --problem " + seed_with("pscale.yaml", "tuning:\n  controller: pd-gravity\n  free:\n"
                                               "    - {name: p_scale, lower: 0.1, upper: 10}\n") + o, 2, "pscale.yaml:5:"},
      {cli() + " tune --free kp,kp1" + o, 2, "--free kp,kp1"},
      {cli() + " frobnicate", 2, "unknown subcommand 'frobnicate'"},
      {cli() + " simulate --controller robust --kp ''" + o, 2, "empty value"},
      {cli() + " tune --optimizer ''" + o, 2, "empty value"},
      {cli() + " tune --seed -2" + o, 2, "--seed"},
      {cli() + " model --q 0,0,0.5,0,", 2, "item 5 is empty"},
      {cli() + " bench --optimizers ',,,' --no-figure" + o, 2, "is empty"},
  });
  // Data logs: a step that is not uniform is named at its line, with the file; a UTF-8
  // byte-order mark is not part of the first column's name.
  const std::string header = "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4\n";
  write(d + "/gap.csv", header + "0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0,0\n0.003,0,0,0,0,0,0,0,0\n");
  write(d + "/bom.csv", "\xEF\xBB\xBF" + header + "0,0,0,0,0,0,0,0,0\n");
  expect_messages({
      {cli() + " identify --no-closed-loop --data " + d + "/gap.csv" + o, 2, "gap.csv:4: column 't' = 0.003"},
  });
  const auto bom = run_command(cli() + " identify --no-closed-loop --data " + d + "/bom.csv" + o);
  EXPECT_EQ(bom.status, 2);
  EXPECT_EQ(bom.err.find("missing column"), std::string::npos) << bom.err;
}

}  // namespace
}  // namespace robotune
