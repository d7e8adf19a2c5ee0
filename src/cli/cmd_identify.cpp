// robotune identify: dynamic-parameter identification with Ceres.

#include <iomanip>
#include <iostream>
#include <memory>

#include "chain_commands.hpp"
#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/figures.hpp"

namespace robotune::cli {
namespace {

struct IdentifyOptions {
  std::string data, excitation, noise_q, noise_tau, loss, problem, out = "out";
  bool json = false, no_closed_loop = false, plot = false;
};

// A robot file's problem: the main job's identification (the numerical base parameters from
// a Fourier excitation simulated on the plant, Ceres and QR) and the closed loop on the
// identified model.
int run_chain_identify(const IdentifyOptions& o, Problem problem) {
  reject_options("identify", problem,
                 {{"--data", !o.data.empty(), "identification from a log is the SCARA's so far"},
                  {"--excitation", !o.excitation.empty() && parse_choice<ExcitationKind>(o.excitation, "--excitation") == ExcitationKind::kSeed,
                   "a robot file's excitation is a Fourier series"}});
  const int n = problem.chain.dof;
  if (!o.noise_q.empty()) problem.chain.id_noise_q = parse_joint_values("--noise-q", o.noise_q, n, true);
  if (!o.noise_tau.empty()) problem.chain.id_noise_tau = parse_joint_values("--noise-tau", o.noise_tau, n, true);
  if (!o.loss.empty()) problem.identification.loss = parse_choice<RobustLoss>(o.loss, "--loss");
  ChainCommandStages stages{ChainStage::kIdentify, false, !o.no_closed_loop};
  stages.plot = o.plot;
  const ChainCommandResult r = run_chain_command("identify", problem, o.out, o.json, stages);
  const ChainPipelineSummary& s = r.summary;
  if (o.json) {
    nlohmann::json j = chain_summary_json(s)["identify"];
    j["excitation"] = choice_name(ExcitationKind::kFourier);
    j["loss"] = choice_name(problem.identification.loss);
    j["noise_q"] = std::vector<double>(problem.chain.id_noise_q.data(), problem.chain.id_noise_q.data() + n);
    j["noise_tau"] = std::vector<double>(problem.chain.id_noise_tau.data(), problem.chain.id_noise_tau.data() + n);
    j["parameters"] = nlohmann::json::array();
    for (const ChainBaseParameter& p : s.id_parameters)
      j["parameters"].push_back({{"name", p.name},
                                 {"estimate", p.estimate},
                                 {"std_dev", p.std_dev},
                                 {"truth", p.truth},
                                 {"relative_error", p.relative_error},
                                 {"poorly_excited", p.poorly_excited}});
    j["parameters_file"] = r.file("identified_base_parameters.csv");
    j["model_file"] = r.file("identified.yaml");
    if (o.plot) j["figures"] = r.figures;
    print_json(j);
    return kExitOk;
  }
  std::cout << s.brief_report() << "\n"
            << std::left << std::setw(40) << "base parameter" << std::setw(15) << "estimate" << std::setw(13) << "std dev"
            << std::setw(15) << "truth" << "rel. error\n";
  for (const ChainBaseParameter& p : s.id_parameters)
    std::cout << std::setw(40) << p.name << std::setw(15) << std::setprecision(6) << p.estimate << std::setw(13)
              << std::setprecision(3) << p.std_dev << std::setw(15) << std::setprecision(6) << p.truth
              << std::setprecision(3) << p.relative_error << (p.poorly_excited ? "  (poorly excited)" : "") << "\n";
  std::cout << "wrote " << r.file("identified_base_parameters.csv") << " and " << r.file("identified.yaml")
            << " (a model file for --model)\n";
  return kExitOk;
}

int run_identify(const IdentifyOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain_identify(o, problem);
  IdentificationSection section = problem.identification;
  if (!o.excitation.empty()) section.excitation = parse_choice<ExcitationKind>(o.excitation, "--excitation");
  if (!o.noise_q.empty()) section.noise_q = parse_vec4("--noise-q", o.noise_q, true);
  if (!o.noise_tau.empty()) section.noise_tau = parse_vec4("--noise-tau", o.noise_tau, true);
  if ((section.noise_q.array() < 0).any() || (section.noise_tau.array() < 0).any())
    throw Error("--noise-q and --noise-tau must be >= 0");
  if (!o.loss.empty()) section.loss = parse_choice<RobustLoss>(o.loss, "--loss");

  OutputFolder out(o.out, "identify");  // writable and locked before the work
  const IdentificationReport report = identify(problem, section, o.data, !o.no_closed_loop);
  const std::string model_file = out.final_path("identified.yaml");
  std::string data_file;
  if (report.generated) {
    data_file = out.final_path("data.csv");
    write_data_csv(out.stage("data.csv"), report.data);
  }
  write_model_file(out.stage("identified.yaml"), report.model, &report.estimate.std_dev,
                   "identified by robotune identify from " +
                       (o.data.empty() ? std::string("generated data (") + choice_name(section.excitation) +
                                             " excitation)"
                                       : o.data));
  // A model file that the model loader would reject is a failed identification, not an
  // output: nothing is written and the status is 1.
  try {
    load_model_file(out.stage("identified.yaml"), problem.robot.limits);
  } catch (const Error& e) {
    throw NumericalFailure(std::string("identify: the identified model is not usable as a "
                                       "controller model (") + e.what() +
                           "); nothing was written. Excite the robot more (a longer or richer "
                           "excitation) or lower the noise");
  }

  using Model = ScaraModel<double>;
  nlohmann::json j;
  if (o.plot) {
    std::vector<std::string> figures;
    figures = figure_files(plot_identification(out.staging_dir(), report, report.validation));
    for (std::string& f : figures) f = out.published(f);
    j["figures"] = figures;
  }
  j["samples"] = report.samples;
  j["excitation"] = o.data.empty() ? choice_name(section.excitation) : "log";
  j["loss"] = choice_name(section.loss);
  j["noise_q"] = to_json(section.noise_q);
  j["noise_tau"] = to_json(section.noise_tau);
  j["parameters"] = nlohmann::json::array();
  for (int i = 0; i < Model::kNumBaseParameters; ++i) {
    nlohmann::json p{{"name", Model::kBaseParameterNames[i]},
                     {"estimate", report.estimate.pi(i)},
                     {"std_dev", report.estimate.std_dev(i)},
                     {"qr_estimate", report.baseline.pi(i)}};
    if (report.generated) {
      p["truth"] = report.truth(i);
      p["relative_error"] = report.relative_error(i);
    }
    j["parameters"].push_back(p);
  }
  j["validation_rms_torque"] = to_json(report.validation_rms_torque);
  j["validation_source"] = report.validation_source;
  j["condition_number"] = report.estimate.condition_number;
  j["poorly_excited"] = nlohmann::json::array();
  for (int i : report.estimate.poorly_excited)
    j["poorly_excited"].push_back(Model::kBaseParameterNames[i]);
  j["physically_consistent"] = report.estimate.physically_consistent;
  j["solver"] = report.estimate.message;
  j["model_file"] = model_file;
  if (!data_file.empty()) j["data_file"] = data_file;
  for (const ClosedLoopComparison& c : report.closed_loop)
    j["closed_loop"][c.controller] = {{"cost_identified", c.identified},
                                      {"cost_nominal", c.nominal},
                                      {"cost_exact", c.exact},
                                      {"max_abs_joint_error_identified", to_json(c.identified_max_error)},
                                      {"max_abs_joint_error_nominal", to_json(c.nominal_max_error)},
                                      {"max_abs_joint_error_exact", to_json(c.exact_max_error)}};
  out.commit();
  if (o.json) {
    print_json(j);
    return kExitOk;
  }
  std::cout << report.brief_report() << "\n\n"
            << std::left << std::setw(14) << "parameter" << std::setw(15) << "estimate"
            << std::setw(13) << "std dev" << std::setw(15) << "truth" << "rel. error\n";
  for (int i = 0; i < Model::kNumBaseParameters; ++i) {
    std::cout << std::setw(14) << Model::kBaseParameterNames[i] << std::setw(15)
              << std::setprecision(6) << report.estimate.pi(i) << std::setw(13)
              << std::setprecision(3) << report.estimate.std_dev(i);
    if (report.generated)
      std::cout << std::setw(15) << std::setprecision(6) << report.truth(i)
                << std::setprecision(3) << report.relative_error(i);
    std::cout << "\n";
  }
  for (const ClosedLoopComparison& c : report.closed_loop)
    std::cout << c.controller << " control, seed scenario cost: identified " << c.identified
              << ", nominal " << c.nominal << ", exact " << c.exact << "\n";
  std::cout << "wrote " << model_file << (data_file.empty() ? "" : " and " + data_file) << "\n";
  return kExitOk;
}

}  // namespace

void register_identify(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* sub = app.add_subcommand(
      "identify",
      "Identify the dynamic base parameters with Ceres, from a CSV log (--data) or from data\n"
      "generated by simulating the plant (with its payload) along an excitation. Writes\n"
      "identified.yaml (a controller model for --model) and, for generated data, data.csv;\n"
      "reports each parameter's estimate, standard deviation and, when known, truth and\n"
      "relative error, and validation_rms_torque on a second trajectory.");
  sub->add_option("--data", o->data,
                  "CSV log with t, q1..q4, tau1..tau4 [, qd1..qd4, qdd1..qdd4]");
  sub->add_option("--excitation", o->excitation, "seed (the seed path) or fourier (default)")
      ->check(CLI::IsMember(choice_names<ExcitationKind>()));
  sub->add_option("--noise-q", o->noise_q,
                  "std dev of the measured q: V or V1,V2,V3,V4 [rad, m] (default 1e-6)");
  sub->add_option("--noise-tau", o->noise_tau,
                  "std dev of the measured tau: V or V1,V2,V3,V4 [N m, N] (default 0.05)");
  sub->add_option("--loss", o->loss, "none, huber or cauchy")
      ->check(CLI::IsMember(choice_names<RobustLoss>()));
  sub->add_flag("--no-closed-loop", o->no_closed_loop,
                "skip the closed-loop comparison on the seed scenario");
  sub->add_option("--problem", o->problem, "problem file (default: the embedded seed)");
  sub->add_option("--out", o->out, "output folder (created if missing)")->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->add_flag("--plot", o->plot, "also write the torque and parameter figures (PNG and SVG)");
  sub->callback([o] {
    const int rc = run_identify(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
