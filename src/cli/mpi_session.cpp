// MPI in the CLI (mpi_session.hpp): the session, and the benchmark spread over the ranks.

#include "mpi_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/evaluation_threads.hpp"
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
// Rank 0 has released every other rank (the benchmark's hand-out or the scenario service
// ended): none waits for it any more, so a failing status need not abort them.
bool g_released = false;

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
  g_world.launched = true;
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
  // A rank that fails while others may still wait for it aborts them all; rank 0 after it
  // has released the others (an interrupted benchmark that wrote what finished) ends with
  // its status like any process, which mpirun passes on.
  if (status != 0 && g_world.size > 1 && !(g_world.rank == 0 && g_released)) PMPI_Abort(MPI_COMM_WORLD, status);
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
  g_released = true;  // every worker was told there is no more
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
// ----------------------------------------------------------------- scenarios over the ranks
namespace {

constexpr int kStopServing = 0, kEvaluate = 1;
// How a rank's share of an evaluation went.
constexpr double kShareOk = 0, kShareInterrupted = 1, kShareError = 2, kShareNumerical = 3;

// A rank's share of one evaluation as the gathers carry it: numbers [status, then per
// term: cost, failed, the length of its note, the number m of its extras, its gradient (with
// the gradient), its m extras, their gradients row after row (with the gradient)], and text
// (the notes in order, or the error's message).
struct Share {
  std::vector<double> numbers;
  std::string text;
};

// A count that a share carries as a double: a whole number from 0 to `room`.
bool count_within(double v, std::size_t room) {
  return std::isfinite(v) && v >= 0.0 && v <= static_cast<double>(room) && v == std::floor(v);
}

std::vector<int> share_of(int rank, int scenarios) {
  std::vector<int> out;
  for (int i = rank; i < scenarios; i += g_world.size) out.push_back(i);
  return out;
}

// This rank's share, on evaluation_threads() threads (--threads; 1 by default under a
// launcher): scenario_threads over the share's own positions, so the terms are the same.
std::vector<ScenarioTerm> run_here(const ScenarioRunner& here, const std::vector<int>& mine) {
  const ScenarioRunner positions = [&](const std::vector<int>& at) {
    std::vector<int> indices;
    for (int k : at) indices.push_back(mine[static_cast<std::size_t>(k)]);
    return here(indices);
  };
  return scenario_threads(evaluation_threads())(Eigen::VectorXd(), false, static_cast<int>(mine.size()), positions);
}

// The share of a rank whose work threw: a stop, a numerical failure or another error, with
// its message. Called inside a catch block (it rethrows the exception being handled).
Share failed_share() {
  try {
    throw;
  } catch (const Interrupted& e) {
    return {{kShareInterrupted}, e.what()};
  } catch (const NumericalFailure& e) {
    return {{kShareNumerical}, e.what()};
  } catch (const std::exception& e) {
    return {{kShareError}, e.what()};
  }
}

Share run_share(const ScenarioRunner& here, int scenarios) {
  Share s;
  try {
    s.numbers.push_back(kShareOk);
    for (const ScenarioTerm& t : run_here(here, share_of(g_world.rank, scenarios))) {
      s.numbers.insert(s.numbers.end(), {t.cost, t.failed ? 1.0 : 0.0, static_cast<double>(t.note.size()),
                                         static_cast<double>(t.extras.size())});
      s.numbers.insert(s.numbers.end(), t.gradient.data(), t.gradient.data() + t.gradient.size());
      s.numbers.insert(s.numbers.end(), t.extras.data(), t.extras.data() + t.extras.size());
      for (Eigen::Index i = 0; i < t.extras_gradient.rows(); ++i)
        for (Eigen::Index j = 0; j < t.extras_gradient.cols(); ++j) s.numbers.push_back(t.extras_gradient(i, j));
      s.text += t.note;
    }
  } catch (const std::exception&) {
    s = failed_share();
  }
  return s;
}

// Every rank's share, at rank 0 (the others get an empty list).
std::vector<Share> gather_shares(const Share& mine) {
  const int size = g_world.size;
  const int counts[2] = {static_cast<int>(mine.numbers.size()), static_cast<int>(mine.text.size())};
  std::vector<int> all_counts(2 * static_cast<std::size_t>(size));
  PMPI_Gather(counts, 2, MPI_INT, all_counts.data(), 2, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> numbers(size), texts(size), number_at(size), text_at(size);
  int total_numbers = 0, total_text = 0;
  for (int r = 0; r < size; ++r) {
    numbers[r] = all_counts[2 * r];
    texts[r] = all_counts[2 * r + 1];
    number_at[r] = total_numbers;
    text_at[r] = total_text;
    total_numbers += numbers[r];
    total_text += texts[r];
  }
  std::vector<double> number_buffer(static_cast<std::size_t>(std::max(1, total_numbers)));
  std::string text_buffer(static_cast<std::size_t>(std::max(1, total_text)), '\0');
  PMPI_Gatherv(mine.numbers.data(), counts[0], MPI_DOUBLE, number_buffer.data(), numbers.data(), number_at.data(),
               MPI_DOUBLE, 0, MPI_COMM_WORLD);
  PMPI_Gatherv(mine.text.data(), counts[1], MPI_CHAR, text_buffer.data(), texts.data(), text_at.data(), MPI_CHAR, 0,
               MPI_COMM_WORLD);
  std::vector<Share> out;
  if (g_world.rank != 0) return out;
  for (int r = 0; r < size; ++r)
    out.push_back({std::vector<double>(number_buffer.begin() + number_at[r],
                                       number_buffer.begin() + number_at[r] + numbers[r]),
                   text_buffer.substr(static_cast<std::size_t>(text_at[r]), static_cast<std::size_t>(texts[r]))});
  return out;
}

}  // namespace

ScenarioRanks::~ScenarioRanks() {
  int header[4] = {kStopServing, 0, 0, 0};
  PMPI_Bcast(header, 4, MPI_INT, 0, MPI_COMM_WORLD);
  g_released = true;
}

ScenarioDistributor ScenarioRanks::distributor() {
  return [](const Eigen::VectorXd& x, bool gradient, int scenarios, const ScenarioRunner& here) {
    const int dim = static_cast<int>(x.size());
    int header[4] = {kEvaluate, gradient ? 1 : 0, dim, scenarios};
    PMPI_Bcast(header, 4, MPI_INT, 0, MPI_COMM_WORLD);
    Eigen::VectorXd point = x;
    PMPI_Bcast(point.data(), dim, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const std::vector<Share> shares = gather_shares(run_share(here, scenarios));
    // A stop on any rank stops the evaluation; else the first rank's error, as its own.
    for (const Share& s : shares)
      if (s.numbers.front() == kShareInterrupted) throw Interrupted(s.text);
    for (std::size_t r = 0; r < shares.size(); ++r) {
      const Share& s = shares[r];
      const std::string where = r == 0 ? std::string() : "rank " + std::to_string(r) + ": ";
      if (s.numbers.front() == kShareNumerical) throw NumericalFailure(where + s.text);
      if (s.numbers.front() == kShareError) throw Error(where + s.text);
    }
    std::vector<ScenarioTerm> terms(static_cast<std::size_t>(scenarios));
    for (int r = 0; r < static_cast<int>(shares.size()); ++r) {
      const Share& s = shares[static_cast<std::size_t>(r)];
      std::size_t at = 1, text_at = 0;
      // The next k numbers of rank r's share; a share too short is the rank's error.
      auto take = [&](std::size_t k) {
        if (s.numbers.size() - at < k)
          throw Error("rank " + std::to_string(r) + " returned " + std::to_string(s.numbers.size()) +
                      " numbers, too few for its " + std::to_string(share_of(r, scenarios).size()) + " scenarios");
        const double* p = s.numbers.data() + at;
        at += k;
        return p;
      };
      for (int i : share_of(r, scenarios)) {
        ScenarioTerm& t = terms[static_cast<std::size_t>(i)];
        const double* head = take(4);
        t.cost = head[0];
        t.failed = head[1] != 0.0;
        // Counts checked before they are cast: a note inside the text, extras inside the numbers.
        if (!count_within(head[2], s.text.size() - text_at) || !count_within(head[3], s.numbers.size() - at))
          throw Error("rank " + std::to_string(r) + " returned a malformed term for scenario " + std::to_string(i));
        const auto note_length = static_cast<std::size_t>(head[2]);
        const auto extras = static_cast<Eigen::Index>(head[3]);
        t.note = s.text.substr(text_at, note_length);
        text_at += note_length;
        if (gradient) t.gradient = Eigen::Map<const Eigen::VectorXd>(take(static_cast<std::size_t>(dim)), dim);
        t.extras = Eigen::Map<const Eigen::VectorXd>(take(static_cast<std::size_t>(extras)), extras);
        if (gradient)
          t.extras_gradient = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
              take(static_cast<std::size_t>(extras * dim)), extras, dim);
      }
      if (at != s.numbers.size())
        throw Error("rank " + std::to_string(r) + " returned " + std::to_string(s.numbers.size()) + " numbers for " +
                    std::to_string(share_of(r, scenarios).size()) + " scenarios, " +
                    std::to_string(s.numbers.size() - at) + " more than their terms");
    }
    return terms;
  };
}

ScenarioService scenario_service(std::shared_ptr<const ChainTuningCost> cost) {
  return {static_cast<int>(cost->start().size()), cost->scenarios(),
          [cost](const Eigen::VectorXd& x, const std::vector<int>& indices, bool gradient) {
            return cost->scenario_terms(x, indices, gradient);
          }};
}

ScenarioService scenario_service(std::shared_ptr<const TuningObjective> objective) {
  return {objective->space().size(), objective->scenario_count(),
          [objective](const Eigen::VectorXd& x, const std::vector<int>& indices, bool gradient) {
            return objective->scenario_terms(x, indices, gradient);
          }};
}

void serve_scenarios(const std::function<ScenarioService()>& make_service) {
  // A cost this rank cannot build (a stop during the set-up, a file it cannot read) answers
  // every evaluation with its error, which rank 0 reports, instead of leaving the world.
  ScenarioService service;
  Share failed;
  try {
    service = make_service();
  } catch (const std::exception&) {
    failed = failed_share();
  }
  const bool ready = static_cast<bool>(service.terms);
  const int dim = ready ? service.dimension : 0, scenarios = ready ? service.scenarios : 0;
  for (;;) {
    int header[4] = {0, 0, 0, 0};
    PMPI_Bcast(header, 4, MPI_INT, 0, MPI_COMM_WORLD);
    if (header[0] == kStopServing) return;
    const bool gradient = header[1] != 0;
    Eigen::VectorXd x(header[2]);
    PMPI_Bcast(x.data(), header[2], MPI_DOUBLE, 0, MPI_COMM_WORLD);
    // One point (its scenarios) or a batch of points one after the other (their (point,
    // scenario) pairs, point-major: ScenarioDistributor).
    const int points = dim > 0 ? header[2] / dim : 1;
    Share share;
    if (!ready)
      share = failed;
    else if (header[2] == 0 && header[3] == scenarios && !gradient)  // the baseline
      share = run_share([&](const std::vector<int>& indices) { return service.terms(x, indices, false); }, scenarios);
    else if ((dim > 0 && header[2] % dim != 0) || header[3] != points * scenarios)
      share = {{kShareError}, "its problem has " + std::to_string(scenarios) + " tuning scenarios and " +
                                  std::to_string(dim) + " coordinates; rank 0 asked for " + std::to_string(header[3]) +
                                  " (point, scenario) pairs of " + std::to_string(header[2]) + " coordinates"};
    else
      share = run_share(
          [&](const std::vector<int>& pairs) {
            return batch_scenario_terms(x, dim, scenarios, pairs, [&](const Eigen::VectorXd& at, const std::vector<int>& indices) {
              return service.terms(at, indices, gradient);
            });
          },
          header[3]);
    gather_shares(share);
  }
}
#endif

}  // namespace robotune::cli
