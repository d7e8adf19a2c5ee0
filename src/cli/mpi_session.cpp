// MPI in the CLI (mpi_session.hpp): the session, and the benchmark spread over the ranks.

#include "mpi_session.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/objective.hpp"

#if ROBOTUNE_WITH_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

// Every MPI call here goes through the standard's profiling names (PMPI_*): the sequential
// MUMPS that Ipopt links (Debian's libdmumps_seq) defines its own MPI_Init, MPI_Comm_rank
// and MPI_Finalize stubs, and being first in the link order they would answer instead of
// Open MPI's (every rank 0, MPI never finalised). No library but MPI defines PMPI_*.

namespace robotune::cli {
namespace {

MpiWorld g_world;
bool g_started = false;

// The launcher's word on how many processes it started (0: no launcher): Open MPI's
// mpirun, then PMI (MPICH's hydra, srun --mpi=pmi2); PMIx alone (srun --mpi=pmix) gives
// no size here, which MPI then tells.
int launcher_size() {
  for (const char* key : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(key)) return std::max(1, std::atoi(v));
  return std::getenv("PMIX_RANK") || std::getenv("PMI_RANK") ? 1 : 0;
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (launcher_size() == 0) return;
#if ROBOTUNE_WITH_MPI
  int provided = 0;
  // Only the main thread calls MPI (rank 0's own runs go on a thread of their own).
  PMPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_started = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
#else
  (void)argc;
  (void)argv;
#endif
}

void MpiSession::finish(int status) {
#if ROBOTUNE_WITH_MPI
  if (!g_started) return;
  g_started = false;
  if (status != 0 && g_world.size > 1) PMPI_Abort(MPI_COMM_WORLD, status);
  PMPI_Finalize();
#else
  (void)status;
#endif
}

MpiSession::~MpiSession() { finish(0); }

const MpiWorld& mpi_world() { return g_world; }

int processes_without_mpi() {
#if ROBOTUNE_WITH_MPI
  return 1;
#else
  return std::max(1, launcher_size());
#endif
}

#if ROBOTUNE_WITH_MPI
namespace {

constexpr int kAsk = 1;   // worker → rank 0: the outcome of its last run (empty at first), and "next?"
constexpr int kGive = 2;  // rank 0 → worker: the index of its next run, or -1: no more
// A worker's outcome that is an exception (a SCARA baseline's failure): the mark, '1' for a
// NumericalFailure or '2' for any other, then its message.
constexpr const char* kErrorMark = "error:";

std::string error_text(const std::exception& e) {
  return kErrorMark + std::string(dynamic_cast<const NumericalFailure*>(&e) ? "1" : "2") + e.what();
}

[[noreturn]] void rethrow_text(const std::string& text) {
  const std::size_t skip = std::char_traits<char>::length(kErrorMark);
  const std::string what = text.substr(skip + 1);
  if (text[skip] == '1') throw NumericalFailure(what);
  throw Error(what);
}

// A worker rank: asks, runs, reports, until rank 0 says there is no more.
void work_on_rank(BenchRunner& runner) {
  std::string result;
  for (;;) {
    PMPI_Send(result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kAsk, MPI_COMM_WORLD);
    long long index = -1;
    PMPI_Recv(&index, 1, MPI_LONG_LONG, 0, kGive, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) return;
    try {
      result = bench_outcome_text(runner.run(static_cast<std::size_t>(index)));
    } catch (const std::exception& e) {
      result = error_text(e);
    }
  }
}

}  // namespace

BenchReport run_bench_on_ranks(const BenchSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  BenchRunner runner(settings);
  if (g_world.rank != 0) {
    work_on_rank(runner);
    return {};
  }
  const std::size_t total = runner.plan().size();
  BenchReport report;
  report.planned_runs = total;
  report.not_run = runner.skipped();
  // The order runs are handed out in: a robot file's first (they cost most), so that the
  // last runs to finish are short ones; the rows are sorted back at the end.
  std::vector<std::size_t> order(total);
  for (std::size_t k = 0; k < total; ++k) order[k] = k;
  std::stable_partition(order.begin(), order.end(), [&](std::size_t k) { return runner.plan()[k].robot_file; });
  std::mutex mutex;  // guards next, stop, error and report
  std::size_t next = 0;  // in `order`
  bool stop = false;
  std::string error;          // a worker's exception (error_text)
  std::exception_ptr failure;  // rank 0's own
  auto take = [&]() -> long long {
    std::lock_guard<std::mutex> lock(mutex);
    if (stop || tuning_stop_requested() || next >= total) return -1;
    return static_cast<long long>(order[next++]);
  };
  auto record = [&](BenchOutcome o) {
    std::lock_guard<std::mutex> lock(mutex);
    if (o.kind == BenchOutcome::kStopped) return;
    if (o.kind == BenchOutcome::kRun && o.run.status == TuningStatus::kInterrupted) stop = true;
    const std::size_t before = report.not_run.size();
    const bool row = o.kind == BenchOutcome::kRun;
    const std::string line = runner.progress_line(o);
    add_outcome(std::move(o), report);
    if (settings.progress && (row || report.not_run.size() > before)) settings.progress(line);
  };
  auto fail = [&](const std::string& text, std::exception_ptr own_failure) {
    std::lock_guard<std::mutex> lock(mutex);
    if (error.empty() && !failure) {
      error = text;
      failure = own_failure;
    }
    stop = true;
  };
  // Rank 0's own runs, on a thread beside the one that serves the other ranks.
  std::thread own([&] {
    for (long long i; (i = take()) >= 0;) {
      try {
        record(runner.run(static_cast<std::size_t>(i)));
      } catch (const std::exception&) {
        fail("", std::current_exception());
      }
    }
  });
  int working = g_world.size - 1;
  while (working > 0) {
    // Polled with a pause: a blocking probe would spin a core that rank 0's runs need.
    int arrived = 0;
    MPI_Status status;
    PMPI_Iprobe(MPI_ANY_SOURCE, kAsk, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    int count = 0;
    PMPI_Get_count(&status, MPI_CHAR, &count);
    std::string text(static_cast<std::size_t>(count), '\0');
    PMPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, kAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const std::string where = "bench: rank " + std::to_string(status.MPI_SOURCE);
    if (text.rfind(kErrorMark, 0) == 0)
      fail(text, nullptr);
    else if (!text.empty())
      record(bench_outcome_from_text(text, where));
    const long long index = take();
    PMPI_Send(&index, 1, MPI_LONG_LONG, status.MPI_SOURCE, kGive, MPI_COMM_WORLD);
    if (index < 0) --working;
  }
  own.join();
  if (failure) std::rethrow_exception(failure);
  if (!error.empty()) rethrow_text(error);
  runner.finish(report);
  report.interrupted = tuning_stop_requested() || stop;
  if (report.interrupted)
    report.interrupted_by = tuning_stop_requested() ? stop_signal_name() : std::string("a stop on another rank");
  check_bench_ran(report, settings.problems.size(), "bench");
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}
#endif

}  // namespace robotune::cli
