// robotune: trajectory planning, control, identification and gain tuning of manipulators.

#include <iostream>

#include "common.hpp"
#include "robotune/error.hpp"

int main(int argc, char** argv) {
  using namespace robotune::cli;
  CLI::App app{
      "robotune: trajectory planning, control, dynamic-parameter identification and gain\n"
      "tuning of robot manipulators. Without --problem every command uses the embedded\n"
      "seed problem (the 4-DOF SCARA of problems/scara_seed.yaml).\n"
      "Exit status: 0 success, 1 numerical failure, 2 usage or input error, 130 interrupted."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "robotune 0.1.0");
  register_run(app);
  register_model(app);
  register_ik(app);
  register_plan(app);
  register_clik(app);
  register_simulate(app);
  register_identify(app);
  register_tune(app);
  register_bench(app);
  register_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::cerr << "robotune: " << e.what() << "\n(see robotune --help)" << std::endl;
    return kExitUsage;
  } catch (const robotune::Error& e) {
    std::cerr << "robotune: " << e.what() << std::endl;
    return kExitUsage;
  } catch (const robotune::NumericalFailure& e) {
    std::cerr << "robotune: " << e.what() << std::endl;
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "robotune: internal error: " << e.what() << std::endl;
    return kExitFailure;
  }
  return kExitOk;
}
