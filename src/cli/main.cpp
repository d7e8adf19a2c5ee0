// robotune: trajectory planning, control, identification and gain tuning of manipulators.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include <glog/logging.h>

#include "common.hpp"
#include "mpi_session.hpp"
#include "io/yaml_reader.hpp"
#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

namespace {

// Every option that takes a value refuses an empty one ("--kp ''" is a mistake, not "use
// the default").
void refuse_empty_values(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    for (CLI::Option* opt : sub->get_options([](const CLI::Option* o) {
           return o->get_type_size_max() > 0 && o->get_expected_min() > 0;
         }))
      opt->check(CLI::Validator(
          [](std::string& v) { return v.empty() ? std::string("an empty value is not allowed") : std::string(); },
          ""));
    refuse_empty_values(*sub);
  }
}

// "robotune frobnicate": CLI11 would say "A subcommand is required".
int unknown_subcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return 0;
  std::vector<std::string> names;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == argv[1]) return 0;
    names.push_back(sub->get_name());
  }
  std::string msg = std::string("robotune: unknown subcommand '") + argv[1] + "'";
  const std::string hint = robotune::closest_match(argv[1], names);
  if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
  msg += "; the subcommands are:";
  for (const auto& n : names) msg += " " + n;
  std::cerr << msg << "\n(see robotune --help)" << std::endl;
  return robotune::cli::kExitUsage;
}

// The result of model, ik, --json … lives on stdout: a failed write is a failed run.
int check_stdout(int rc) {
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "robotune: cannot write to standard output: " << std::strerror(errno) << std::endl;
    return rc == robotune::cli::kExitOk ? robotune::cli::kExitFailure : rc;
  }
  return rc;
}

}  // namespace

namespace {

// Under mpirun or srun, only bench (its runs) and tune (its scenarios) share their
// work over the ranks: any other command would run whole on every rank, into the same
// files. Refused on every rank (rank 0 says why).
int refuse_ranks(int argc, char** argv) {
  using namespace robotune::cli;
  const int without_mpi = processes_without_mpi(), ranks = std::max(mpi_world().size, without_mpi);
  if (ranks <= 1) return 0;
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (!rank) rank = std::getenv("PMI_RANK");
  if (!rank) rank = std::getenv("PMIX_RANK");
  const bool first = mpi_world().size > 1 ? mpi_world().rank == 0 : (!rank || std::atoi(rank) == 0);
  const std::string command = argc > 1 ? argv[1] : "";
  if (without_mpi > 1) {
    if (first)
      std::cerr << "robotune: started as " << ranks << " processes by mpirun or srun, but this robotune was "
                << "built without MPI (ROBOTUNE_WITH_MPI off): it cannot share work over them; run it as one process, "
                << "or rebuild with MPI (scripts/setup.sh installs it)" << std::endl;
    return kExitUsage;
  }
  if (command == "bench" || command == "tune" || command == "--help" || command == "-h" || command == "--version")
    return 0;
  if (first)
    std::cerr << "robotune " << command << ": runs in one process; under mpirun (" << ranks
              << " ranks) only `robotune bench` and `robotune tune` share their work over the ranks: run it without "
              << "mpirun" << std::endl;
  return kExitUsage;
}

int run(int argc, char** argv) {
  using namespace robotune::cli;
  if (const int rc = refuse_ranks(argc, argv)) return rc;
  // Under a launcher of several ranks the ranks are the parallelism: one evaluation thread
  // each unless --threads says otherwise.
  if (robotune::cli::mpi_world().size > 1) robotune::set_evaluation_threads(1);
  // Before anything else: a Ctrl-C or a SIGTERM from now on sets the stop flag that every
  // long loop polls (see robotune/io/interrupt.hpp).
  robotune::install_stop_handlers();
  // Ceres logs through glog: initialised, and quiet below errors, so that a solver's
  // warnings do not interleave with robotune's own messages (its summary carries them).
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = google::GLOG_ERROR;
  CLI::App app{
      "robotune: trajectory planning, control, dynamic-parameter identification and gain\n"
      "tuning of robot manipulators. Without --problem every command uses the embedded\n"
      "seed problem (the 4-DOF SCARA of problems/scara_seed.yaml).\n"
      "Exit status: 0 success, 1 numerical failure (or a failed write to standard output),\n"
      "2 usage or input error, 130 interrupted (SIGINT or SIGTERM)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "robotune 0.1.0");
  register_run(app);
  register_model(app);
  register_ik(app);
  register_plan(app);
  register_clik(app);
  register_simulate(app);
  register_identify(app);
  register_excite(app);
  register_tune(app);
  register_bench(app);
  register_report(app);
  refuse_empty_values(app);
  if (const int rc = unknown_subcommand(app, argc, argv)) return rc;
  int rc = kExitOk;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::RuntimeError& e) {
    rc = e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::cerr << "robotune: " << e.what() << "\n(see robotune --help)" << std::endl;
    return kExitUsage;
  } catch (const robotune::Interrupted& e) {
    std::cerr << "robotune: " << e.what() << std::endl;
    rc = kExitInterrupted;
  } catch (const std::exception& e) {
    // Work cut short by a stop request may fail for that reason (too few samples …):
    // report the interruption, not its side effect.
    if (robotune::stop_requested()) {
      std::cerr << "robotune: interrupted by " << robotune::stop_signal_name()
                << "; nothing was written (" << e.what() << ")" << std::endl;
      rc = kExitInterrupted;
    } else if (dynamic_cast<const robotune::Error*>(&e)) {
      std::cerr << "robotune: " << e.what() << std::endl;
      rc = kExitUsage;
    } else if (dynamic_cast<const robotune::NumericalFailure*>(&e)) {
      std::cerr << "robotune: " << e.what() << std::endl;
      rc = kExitFailure;
    } else {
      std::cerr << "robotune: internal error: " << e.what() << std::endl;
      rc = kExitFailure;
    }
  }
  return check_stdout(rc);
}

}  // namespace

int main(int argc, char** argv) {
  // MPI only when a launcher started this process (nothing otherwise: mpi_session.hpp).
  robotune::cli::MpiSession mpi(argc, argv);
  const int rc = run(argc, argv);
  mpi.finish(rc);
  return rc;
}
