// robotune identify: dynamic-parameter identification with Ceres.

#include <iomanip>
#include <iostream>
#include <memory>

#include "chain_commands.hpp"
#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/identification/joint_log.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/figures.hpp"

namespace robotune::cli {
namespace {

struct IdentifyOptions {
  std::string data, excitation, noise_q, noise_tau, loss, problem, out = "out";
  std::string columns, units, validation_data, friction;
  bool json = false, no_closed_loop = false, plot = false, consistent = false;
};

// A robot file's problem: the main job's identification (the numerical base parameters from
// a Fourier excitation simulated on the plant, Ceres and QR) and the closed loop on the
// identified model.
int run_chain_identify(const IdentifyOptions& o, Problem problem) {
  reject_options("identify", problem,
                 {{"--excitation", !o.excitation.empty() && parse_choice<ExcitationKind>(o.excitation, "--excitation") == ExcitationKind::kSeed,
                   "a robot file's excitation is a Fourier series"}});
  const int n = problem.chain.dof;
  if (!o.noise_q.empty()) problem.chain.id_noise_q = parse_joint_values("--noise-q", o.noise_q, n, true);
  if (!o.noise_tau.empty()) problem.chain.id_noise_tau = parse_joint_values("--noise-tau", o.noise_tau, n, true);
  if (!o.loss.empty()) problem.identification.loss = parse_choice<RobustLoss>(o.loss, "--loss");
  if (o.consistent) problem.identification.consistent = true;
  if (!o.friction.empty()) problem.identification.friction = parse_choice<FrictionFit>(o.friction, "--friction");
  ChainCommandStages stages;
  stages.last = ChainStage::kIdentify;
  stages.identification_closed_loop = !o.no_closed_loop;
  stages.plot = o.plot;
  if (o.data.empty() && (!o.columns.empty() || !o.units.empty() || !o.validation_data.empty()))
    throw Error(std::string("identify ") +
                (!o.columns.empty() ? "--columns" : !o.units.empty() ? "--units" : "--validation-data") +
                ": describes a log; give the log with --data");
  if (!o.data.empty()) {  // read before the output folder: a bad log writes nothing
    JointLogFormat format;
    format.columns = parse_log_columns(o.columns, n);
    parse_log_units(o.units, format);
    stages.identification_log = std::make_shared<const JointLog>(load_problem_log(problem, o.data, format));
    if (!o.validation_data.empty())
      stages.validation_log = std::make_shared<const JointLog>(load_problem_log(problem, o.validation_data, format));
  }
  const ChainCommandResult r = run_chain_command("identify", problem, o.out, o.json, stages);
  const ChainPipelineSummary& s = r.summary;
  if (o.json) {
    nlohmann::json j = chain_summary_json(s)["identify"];
    j["excitation"] = o.data.empty() ? choice_name(ExcitationKind::kFourier) : "log";
    j["loss"] = choice_name(problem.identification.loss);
    j["noise_q"] = std::vector<double>(problem.chain.id_noise_q.data(), problem.chain.id_noise_q.data() + n);
    j["noise_tau"] = std::vector<double>(problem.chain.id_noise_tau.data(), problem.chain.id_noise_tau.data() + n);
    j["parameters"] = nlohmann::json::array();
    for (const ChainBaseParameter& p : s.id_parameters) {
      nlohmann::json e{{"name", p.name},
                       {"estimate", p.estimate},
                       {"std_dev", p.std_dev},
                       {"poorly_excited", p.poorly_excited},
                       {"relative_std_dev", p.relative_std_dev}};
      if (!s.id_from_log) {  // a log has no truth
        e["truth"] = p.truth;
        e["relative_error"] = p.relative_error;
      }
      j["parameters"].push_back(e);
    }
    if (s.id_consistent)
      for (std::size_t k = 0; k < s.id_parameters.size(); ++k)
        j["parameters"][k]["consistent_estimate"] = s.id_parameters[k].consistent_estimate;
    j["parameters_file"] = r.file("identified_base_parameters.csv");
    j["model_file"] = r.file("identified.yaml");
    if (o.plot) j["figures"] = r.figures;
    print_json(j);
    return kExitOk;
  }
  // A log has no truth: its table shows the relative standard deviation instead. A regrouped
  // name too long for its column gets a line of its own, so that no number runs into it.
  constexpr int name_width = 40;
  std::cout << s.brief_report() << "\n"
            << std::left << std::setw(name_width) << "base parameter" << std::setw(15) << "estimate" << std::setw(13) << "std dev"
            << (s.id_from_log ? "rel. std dev\n" : "truth          rel. error\n");  // truth in 15 columns
  for (const ChainBaseParameter& p : s.id_parameters) {
    if (static_cast<int>(p.name.size()) > name_width - 2) std::cout << p.name << "\n" << std::string(name_width, ' ');
    else std::cout << std::setw(name_width) << p.name;
    std::cout << std::setw(15) << std::setprecision(6) << p.estimate << std::setw(13)
              << std::setprecision(3) << p.std_dev;
    if (s.id_from_log) std::cout << std::setprecision(3) << p.relative_std_dev;
    else std::cout << std::setw(15) << std::setprecision(6) << p.truth << std::setprecision(3) << p.relative_error;
    std::cout << (p.poorly_excited ? "  (poorly excited)" : "") << "\n";
  }
  std::cout << "wrote " << r.file("identified_base_parameters.csv") << " and " << r.file("identified.yaml")
            << " (a model file for --model)\n";
  return kExitOk;
}

int run_identify(const IdentifyOptions& o) {
  const Problem problem = load_problem_option(o.problem, true);
  if (problem.robot.file) return run_chain_identify(o, problem);
  for (const auto& [option, given] : {std::pair<const char*, bool>{"--columns", !o.columns.empty()},
                                      {"--friction", !o.friction.empty()},
                                      {"--units", !o.units.empty()},
                                      {"--validation-data", !o.validation_data.empty()}})
    if (given)
      throw Error(std::string("identify ") + option + ": for a robot file's log (robot.file); the SCARA's log has "
                  "the columns t, q1..q4, tau1..tau4 in SI units (README, identify)");
  IdentificationSection section = problem.identification;
  if (!o.excitation.empty()) section.excitation = parse_choice<ExcitationKind>(o.excitation, "--excitation");
  if (!o.noise_q.empty()) section.noise_q = parse_vec4("--noise-q", o.noise_q, true);
  if (!o.noise_tau.empty()) section.noise_tau = parse_vec4("--noise-tau", o.noise_tau, true);
  if ((section.noise_q.array() < 0).any() || (section.noise_tau.array() < 0).any())
    throw Error("--noise-q and --noise-tau must be >= 0");
  if (!o.loss.empty()) section.loss = parse_choice<RobustLoss>(o.loss, "--loss");
  if (o.consistent) section.physically_consistent = true;  // the SCARA's bounded fit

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
      "relative error, and validation_rms_torque on a second trajectory (on a robot file's\n"
      "problem: or on the log's held-out block, with nominal_validation_rms_torque, the\n"
      "nominal model's on the same samples).");
  sub->add_option("--columns", o->columns,
                  "robot files, with --data: the log's column of each quantity, key=column,... (keys t, q1..qn, "
                  "qd1..qdn optional, tau1..taun; unset keys are their own names), or a YAML file of that map");
  sub->add_option("--units", o->units,
                  "robot files, with --data: t=s|ms|us|ns, q=rad|deg, qd=rad/s|deg/s (default: q's unit per second), "
                  "d=m|mm (prismatic joints), tau=Nm|A (A: motor currents, with identification.torque_constants); "
                  "default SI");
  sub->add_option("--validation-data", o->validation_data,
                  "robot files, with --data: a second log to validate on (default: the last "
                  "identification.validation_fraction of the log, held out)");
  sub->add_option("--data", o->data,
                  "CSV log: the SCARA's with t, q1..q4, tau1..tau4 [, qd1..qd4, qdd1..qdd4]; a robot file's with "
                  "t, q1..qn [, qd1..qdn], tau1..taun (any names and units: --columns, --units)");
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
  sub->add_flag("--consistent", o->consistent,
                 "robot files: also the physically consistent fit (log-Cholesky per link, friction and rotor "
                 "inertias >= 0), whose model becomes the identified one (identification.consistent)");
  sub->add_option("--friction", o->friction,
                  "robot files: the friction fitted: model (the chain's F_v, F_c+, F_c-; default), viscous (F_v "
                  "only), coulomb (F_v, a symmetric F_c and a torque offset per joint) or offset (model's and a torque "
                  "offset per joint; needs robot.drives.<joint>.coulomb_width)")
      ->check(CLI::IsMember(choice_names<FrictionFit>()));
  sub->add_flag("--json", o->json, "print a JSON summary");
  sub->add_flag("--plot", o->plot, "also write the torque and parameter figures (PNG and SVG)");
  sub->callback([o] {
    const int rc = run_identify(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robotune::cli
