// robotune excite: an optimized identification excitation for a robot file's problem.

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/identification/excitation_design.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/model/serial_chain.hpp"

namespace robotune::cli {
namespace {

//! The least points a cycle of the highest harmonic in excitation.csv (simulation.step).
constexpr int kExcitationCsvPointsPerCycle = 20;
//! A design above this condition number gets a note (the Panda's, UR5's and Puma's are 10 to 20).
constexpr double kPoorCondition = 1000.0;

struct ExciteOptions {
  std::string problem, criterion = "cond", out = "out", optimizer, friction;
  int max_evals = 0, starts = 0;
  bool json = false;
};

// A condition number for the summary: null where it is infinite (a random draw that leaves
// some parameter unexcited, and the ratios of such draws).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json finite_or_null(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(finite_or_null(x));
  return a;
}

int run_excite(const ExciteOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  if (!problem.robot.file)
    throw Error("excite: " + problem.source + " is the SCARA's problem; excite designs the excitation of a robot file "
                "(robot.file); the SCARA's Fourier excitation is identification.excitation: fourier");
  const IdentificationSection& sec = problem.identification;
  ExcitationDesignSettings s;
  s.period = sec.period;
  s.harmonics = sec.harmonics;
  s.seed = sec.seed;
  s.acceleration_limit = problem.chain.id_acceleration_limit;
  s.criterion = parse_choice<ExcitationCriterion>(o.criterion, "--criterion");
  s.friction = o.friction.empty() ? sec.friction : parse_choice<FrictionFit>(o.friction, "--friction");
  s.max_evaluations = o.max_evals > 0 ? o.max_evals : sec.excite_evaluations;
  s.starts = o.starts > 0 ? o.starts : sec.excite_starts;
  if (!o.optimizer.empty()) s.algorithm = o.optimizer;
  // excitation.csv samples the period at simulation.step: the trajectory a user sends to the
  // robot must carry the highest harmonic (checked before the design's seconds of work).
  const double finest = s.period / (kExcitationCsvPointsPerCycle * s.harmonics);
  if (s.harmonics >= 2 && s.period > 0.0 && !(problem.simulation.step <= finest * (1.0 + 1e-12))) {
    std::ostringstream m;
    m << problem.source << ": simulation.step = " << problem.simulation.step
      << " s, the step of excite's excitation.csv, is too coarse for harmonic " << s.harmonics << " of a period of "
      << s.period << " s (identification.harmonics, identification.period): at most " << finest << " s ("
      << kExcitationCsvPointsPerCycle << " points a cycle)";
    throw Error(m.str());
  }
  ExcitationCsvLayout csv;  // a bad period is the design's error, which names its key
  if (s.period > 0.0 && std::isfinite(s.period)) {
    try {
      csv = excitation_csv_layout(s.period, problem.simulation.step);
    } catch (const Error& e) {
      throw Error(problem.source + ": identification.period and simulation.step, excitation.csv: " + e.what());
    }
  }
  if (!csv.uniform)
    std::cerr << "robotune excite: simulation.step = " << problem.simulation.step
              << " s does not divide identification.period = " << s.period
              << " s: the last row of excitation.csv, at the period, follows a step of " << csv.last_step << " s\n";
  const SerialChain<double> nominal = SerialChain<double>(problem.robot.file->chain)
                                          .with_payload(problem.controller_model_payload, problem.chain.model_payload_com,
                                                        problem.chain.model_payload_inertia);
  OutputFolder out(o.out, "excite");  // writable and locked before the work
  const bool progress = stderr_is_terminal() && !o.json;
  ExcitationDesign d;
  try {
    d = design_optimal_excitation(nominal, s, [&](int k, double best) {
      if (progress && (k % 100 == 0 || k == s.max_evaluations))
        std::cerr << "\rrobotune excite: " << k << "/" << s.max_evaluations << " evaluations, best "
                  << (s.criterion == ExcitationCriterion::kCond ? "log10(cond) " : "-log det ") << best << std::flush;
    });
  } catch (const Error& e) {  // its keys are the problem's, its joints the robot file's
    throw Error(problem.source + " (robot " + problem.robot.file->path + "): " + e.what());
  }
  if (progress) std::cerr << "\n";
  if (d.condition_number > kPoorCondition)
    std::cerr << "robotune excite: the design's condition number " << d.condition_number << " is above "
              << kPoorCondition << ": the fit will magnify the torque noise up to that many times in some "
                 "combination of the base parameters; check the joint limits (a range or velocity limit near zero "
                 "leaves a joint almost still), or raise identification.harmonics or period\n";
  if (d.starts < s.starts)
    std::cerr << "robotune excite: " << d.starts << " of the " << s.starts << " starts asked: the budget of "
              << s.max_evaluations << " evaluations holds no more runs beside the polish (raise --max-evals)\n";
  write_excitation_file(out.stage("excitation.yaml"), d.excitation, nominal.joint_names(),
                        "robotune excite (" + std::string(choice_name(s.criterion)) + ") for " + problem.source +
                            "; use it with identification.excitation_file");
  write_excitation_csv(out.stage("excitation.csv"), d.excitation, problem.simulation.step);
  auto share = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json j{{"criterion", choice_name(s.criterion)},
                   {"friction", choice_name(s.friction)},
                   {"parameters", d.parameters},
                   {"condition_number", d.condition_number},
                   {"log_det", d.log_det},
                   {"random_condition_numbers", finite_or_null(d.random_condition_numbers)},
                   {"median_random_condition_number", finite_or_null(d.median_random_condition_number)},
                   {"improvement", finite_or_null(d.median_random_condition_number / d.condition_number)},
                   {"period", s.period},
                   {"harmonics", s.harmonics},
                   {"evaluations", d.evaluations},
                   {"optimizer", s.algorithm},
                   {"starts", d.starts},
                   {"status", d.status},
                   {"wall_time_s", d.wall_time_s},
                   {"position_share", share(d.position_share)},
                   {"velocity_share", share(d.velocity_share)},
                   {"acceleration_share", share(d.acceleration_share)},
                   {"effort_share", share(d.effort_share)},
                   {"excitation_file", out.final_path("excitation.yaml")},
                   {"trajectory_file", out.final_path("excitation.csv")}};
  // Any other NaN or infinity in the summary is a failure: nothing is written.
  require_finite_json(j);
  out.commit();
  if (o.json) {
    print_json(j);
    return kExitOk;
  }
  std::cout << "excitation: condition number " << d.condition_number << " (" << choice_name(s.criterion) << ", "
            << d.parameters << " parameters, friction " << choice_name(s.friction) << "), the median of "
            << d.random_condition_numbers.size() << " random draws "
            << d.median_random_condition_number << " (" << d.median_random_condition_number / d.condition_number
            << "x); " << s.algorithm << " from " << d.starts << (d.starts == 1 ? " start, " : " starts, ")
            << d.evaluations << " evaluations, " << d.status << ", " << d.wall_time_s << " s\n"
            << "wrote " << out.final_path("excitation.yaml") << " (identification.excitation_file) and "
            << out.final_path("excitation.csv") << " (t, q, qd, qdd of one period)\n";
  return kExitOk;
}

}  // namespace

void register_excite(CLI::App& app) {
  auto o = std::make_shared<ExciteOptions>();
  CLI::App* sub = app.add_subcommand(
      "excite",
      "Design an identification excitation for a robot file's problem: Fourier-series joint\n"
      "trajectories that start and end at rest, inside the joint position, velocity,\n"
      "acceleration (identification.acceleration_limit) and effort limits, whose coefficients\n"
      "and centres an optimizer chooses to minimize the condition number of the base regressor (or maximize\n"
      "its log-determinant): pagmo2's CMA-ES (when built in; else NLopt's LN_SBPLX) from the best\n"
      "random draws, then an LN_SBPLX polish. Writes excitation.yaml (identification.excitation_file) and\n"
      "excitation.csv (t, q, qd, qdd), and compares with 10 random draws (about the range centres).");
  sub->add_option("--problem", o->problem, "problem file with robot.file");
  sub->add_option("--criterion", o->criterion, "cond (default) or logdet")
      ->check(CLI::IsMember(choice_names<ExcitationCriterion>()));
  sub->add_option("--friction", o->friction,
                  "the friction the identification fits, whose columns the criterion takes: model, viscous, "
                  "coulomb or offset, as identify --friction (default identification.friction, model)")
      ->check(CLI::IsMember(choice_names<FrictionFit>()));
  sub->add_option("--max-evals", o->max_evals, "the budget of all runs and the polish (default identification.excite_evaluations, 10000)")
      ->check(finite_number(1.0));
  sub->add_option("--starts", o->starts, "runs from the best random draws (default identification.excite_starts, 4)")
      ->check(CLI::Range(1, 100));
  sub->add_option("--optimizer", o->optimizer,
                  "a derivative-free algorithm: NLopt's or pagmo2's (default pagmo_cmaes when built in, else LN_SBPLX)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->callback([o] {
    const int rc = run_excite(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
