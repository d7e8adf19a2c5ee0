#include "robotune/identification/identify.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/simulation/problem_simulation.hpp"

namespace robotune {

IdentificationData generate_identification_data(const Problem& problem,
                                                const IdentificationSection& section,
                                                double duration, unsigned seed) {
  Problem p = problem;
  p.simulation.duration = duration;
  p.simulation.on_joint_limit = JointLimitAction::kRecord;  // keep every sample of the log
  SimulationSetup setup = make_simulation_setup(p);
  const double step = p.simulation.step;
  if (section.excitation == ExcitationKind::kFourier) {
    const FourierExcitation ex =
        design_fourier_excitation(nominal_model(p), section.period, section.harmonics, seed);
    setup.setpoints = std::make_shared<SetpointTable<4>>(
        timed_setpoint_table<4>(ex.breakpoints(), duration, step, [&](double t) {
          const PathSample<4> s = ex.evaluate(t);
          return JointSetpoint<4>{s.position, s.velocity, s.acceleration};
        }));
    setup.q0 = setup.setpoints->nodes.front().q;
    setup.qd0 = setup.setpoints->nodes.front().qd;
  }
  const SimulationResult<double, 4> run = run_simulation(setup, true);
  if (run.status == SimulationStatus::kDiverged)
    throw NumericalFailure("identification: the excitation run diverged: " + run.message);
  if (run.status == SimulationStatus::kInterrupted)  // cut short: too few samples to go on with
    throw Interrupted("identification (the excitation run " + run.message + ")");

  // The log holds what a robot's sensors give: q (encoders, with noise), q̇ (as robots log
  // it) and τ (with noise). No model evaluation fills it: q̈ is estimated from the log.
  IdentificationData data;
  std::mt19937_64 rng(seed * 7919u + 17u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const bool noisy_q = (section.noise_q.array() > 0.0).any();
  data.t.reserve(run.log.size());
  data.q.reserve(run.log.size());
  data.qd.reserve(run.log.size());
  data.tau.reserve(run.log.size());
  for (const LogRow<4>& row : run.log) {
    Vector<double, 4> q = row.q, tau = row.tau;
    for (int i = 0; i < 4; ++i) {
      if (section.noise_q(i) > 0) q(i) += section.noise_q(i) * normal(rng);
      if (section.noise_tau(i) > 0) tau(i) += section.noise_tau(i) * normal(rng);
    }
    data.t.push_back(row.t);
    data.q.push_back(q);
    data.qd.push_back(row.qd);
    data.tau.push_back(tau);
  }
  // Noisy encoders: q̇ and q̈ from the filtered q. Exact ones: q̈ by central differences of
  // the logged q̇ (second order in the step).
  if (noisy_q) estimate_derivatives(data, section.filter_cutoff);
  else differentiate_logged_velocity(data);
  return data;
}

std::string IdentificationReport::brief_report() const {
  std::ostringstream s;
  s.precision(4);
  s << "identification on " << samples << " samples: " << estimate.brief_report();
  if (generated) s << "; max relative error " << relative_error.cwiseAbs().maxCoeff();
  s << "; validation torque RMS [" << validation_rms_torque.transpose() << "]";
  return s.str();
}

namespace {

// The fewest samples a fit of the 13 base parameters accepts (4 torques a sample, twice as
// many equations as unknowns).
constexpr std::size_t kMinFitSamples = (2 * ScaraModel<double>::kNumBaseParameters + 3) / 4;
// Beyond this magnitude the squares in the QR overflow double precision.
constexpr double kMaxMagnitude = 1e100;

// Every value of the data finite and below kMaxMagnitude, or an error naming `where`, the
// quantity, the time of the sample and the limit.
void check_magnitudes(const IdentificationData& d, const std::string& where) {
  for (std::size_t k = 0; k < d.size(); ++k) {
    const std::pair<const char*, const Vector<double, 4>*> columns[] = {
        {"q", &d.q[k]}, {"qd", &d.qd[k]}, {"qdd", &d.qdd[k]}, {"tau", &d.tau[k]}};
    for (const auto& [name, v] : columns)
      for (int i = 0; i < 4; ++i)
        if (!std::isfinite((*v)(i)) || std::abs((*v)(i)) > kMaxMagnitude) {
          std::ostringstream s;
          s << where << ": " << name << i + 1 << " = " << (*v)(i) << " at t = " << d.t[k]
            << " s is not finite or beyond " << kMaxMagnitude
            << " (check the units; the fit would overflow double precision)";
          throw Error(s.str());
        }
  }
}

IdentificationData slice(const IdentificationData& d, std::size_t begin, std::size_t end) {
  IdentificationData out;
  const auto b = static_cast<std::ptrdiff_t>(begin), e = static_cast<std::ptrdiff_t>(end);
  out.t.assign(d.t.begin() + b, d.t.begin() + e);
  out.q.assign(d.q.begin() + b, d.q.begin() + e);
  out.qd.assign(d.qd.begin() + b, d.qd.begin() + e);
  out.qdd.assign(d.qdd.begin() + b, d.qdd.begin() + e);
  out.tau.assign(d.tau.begin() + b, d.tau.begin() + e);
  out.has_derivatives = d.has_derivatives;
  return out;
}

std::string vector_text(const Vector<double, 4>& v) {
  std::ostringstream s;
  s << v(0) << ", " << v(1) << ", " << v(2) << ", " << v(3);
  return s.str();
}

EstimationSettings estimation_settings(const IdentificationSection& section) {
  EstimationSettings s;
  s.loss = section.loss;
  s.loss_scale = section.loss_scale;
  s.physically_consistent = section.physically_consistent;
  for (int j = 0; j < 4; ++j) s.torque_sigma(j) = section.noise_tau(j) > 0 ? section.noise_tau(j) : 1.0;
  return s;
}

ClosedLoopComparison compare_closed_loop(const Problem& problem, ControllerType type,
                                         const ScaraModel<double>& identified) {
  Problem p = problem;
  p.simulation.on_joint_limit = JointLimitAction::kRecord;
  const SimulationSetup base = make_simulation_setup(p);
  ClosedLoopComparison c;
  c.controller = controller_type_name(type);
  auto run = [&](const ScaraModel<double>& model, double& cost, Vector<double, 4>& err) {
    SimulationSetup setup = base;
    setup.controller = type;
    setup.controller_model = model;
    const SimulationResult<double, 4> r = run_simulation(setup, false);
    cost = r.metrics.cost;
    err = r.metrics.max_abs_joint_error;
  };
  run(identified, c.identified, c.identified_max_error);
  run(nominal_model(p), c.nominal, c.nominal_max_error);
  run(plant_model(p), c.exact, c.exact_max_error);
  return c;
}

}  // namespace

IdentificationReport identify(const Problem& problem, const IdentificationSection& section,
                              const std::string& data_path, bool closed_loop) {
  IdentificationReport report;
  const ScaraModel<double> kinematics = nominal_model(problem);
  const EstimationSettings settings = estimation_settings(section);
  if (data_path.empty()) {
    report.generated = true;
    report.data = generate_identification_data(problem, section, section.duration, section.seed);
    if (report.data.size() < kMinFitSamples) {
      std::ostringstream s;
      s << "identification.duration = " << section.duration << " s gives " << report.data.size()
        << " usable samples at simulation.step = " << problem.simulation.step << " s; at least "
        << kMinFitSamples << " are needed for 13 base parameters";
      throw Error(s.str());
    }
    check_magnitudes(report.data, "identification (simulated measurements with noise_q = [" +
                                      vector_text(section.noise_q) + "], noise_tau = [" +
                                      vector_text(section.noise_tau) + "])");
  } else {
    IdentificationData log = load_data_csv(data_path, 4 * ScaraModel<double>::kNumBaseParameters);
    const std::size_t rows = log.size();
    if (!log.has_derivatives) estimate_derivatives(log, section.filter_cutoff);
    // The last fifth of the log, a stretch of time the fit never sees, validates it.
    const std::size_t fit = log.size() * 4 / 5;
    if (fit < kMinFitSamples || log.size() - fit < 1) {
      std::ostringstream s;
      s << data_path << ": " << rows << " rows leave " << log.size() << " usable samples";
      if (log.size() < rows)
        s << " (the derivative filter drops 2 / cutoff = " << 2.0 / section.filter_cutoff
          << " s at each end, identification.filter_cutoff = " << section.filter_cutoff << " Hz)";
      s << "; fitting 13 base parameters on 80 % of them and validating on the other 20 % needs "
        << "at least " << (5 * kMinFitSamples + 3) / 4 << " usable samples";
      throw Error(s.str());
    }
    check_magnitudes(log, data_path);
    report.data = slice(log, 0, fit);
    report.validation = slice(log, fit, log.size());
    report.validation_source = "held-out log (the last 20 % of the samples)";
  }
  report.samples = report.data.size();
  report.baseline = estimate_least_squares(kinematics, report.data, settings);
  if (!report.baseline.success) {
    const std::string why = "the data do not excite every base parameter (" +
                            report.baseline.message + "): record a motion of every joint at "
                            "varying speeds and accelerations";
    if (data_path.empty()) throw NumericalFailure("identification: " + why);
    throw Error(data_path + ": " + why);
  }
  report.estimate = estimate_ceres(kinematics, report.data, settings);
  if (!report.estimate.success)
    throw NumericalFailure("identification: Ceres failed: " + report.estimate.message);
  report.model = ScaraModel<double>(kinematics.d0(), kinematics.a1(), kinematics.a2(),
                                    kinematics.gravity(), report.estimate.pi,
                                    problem.robot.limits);
  if (report.generated) {
    report.truth = ScaraModel<double>::base_parameters(problem.robot.scara, problem.plant_payload);
    for (int i = 0; i < ScaraModel<double>::kNumBaseParameters; ++i)
      report.relative_error(i) = report.truth(i) != 0.0
                                     ? (report.estimate.pi(i) - report.truth(i)) / std::abs(report.truth(i))
                                     : report.estimate.pi(i);
  }
  if (report.generated) {  // validation on a second simulated trajectory, not used for fitting
    report.validation = generate_identification_data(problem, section,
                                                     section.validation_duration, section.seed + 1000u);
    report.validation_source = "simulated validation trajectory";
  }
  report.validation_rms_torque =
      torque_prediction_rms(kinematics, report.validation, report.estimate.pi);
  if (closed_loop) {
    report.closed_loop.push_back(compare_closed_loop(problem, ControllerType::kRobust, report.model));
    report.closed_loop.push_back(
        compare_closed_loop(problem, ControllerType::kInverseDynamics, report.model));
  }
  return report;
}

}  // namespace robotune
