// Identification: the regressor against the model's inverse dynamics, recovery of the
// truth from noiseless data, consistency between Ceres and QR, robustness to outliers,
// and clear errors on bad logs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/io/model_file.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune {
namespace {

using Model = ScaraModel<double>;

Problem quick_problem() {
  Problem p = seed_problem();
  p.identification.duration = 4.0;
  p.identification.validation_duration = 1.0;
  return p;
}

double relative_norm(const BaseVector& a, const BaseVector& b, bool skip_small_friction) {
  BaseVector d = a - b, n = b;
  if (skip_small_friction) {  // F11, F22 = 1e-4 are below any torque noise
    d(9) = d(10) = n(9) = n(10) = 0;
  }
  return d.norm() / n.norm();
}

TEST(Regressor, ReproducesTheInverseDynamicsForRandomRobots) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 2.0), v(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    ScaraParameters p;
    p.ml1 *= u(rng); p.ml2 *= u(rng); p.ml3 *= u(rng); p.ml4 = u(rng);
    p.l1 *= u(rng); p.l2 *= u(rng); p.Il1 *= u(rng); p.Il2 *= u(rng); p.Il4 *= u(rng);
    for (int i = 0; i < 4; ++i) { p.kr[i] *= u(rng); p.Im[i] *= u(rng); p.Fm[i] *= u(rng); }
    const Model m = Model::from_physical(p, 3.0 * u(rng), JointLimits<4>());
    const Vector<double, 4> q(v(rng), v(rng), 0.5 + 0.2 * v(rng), v(rng)), qd(v(rng), v(rng), v(rng), v(rng)),
        qdd(v(rng), v(rng), v(rng), v(rng));
    const Vector<double, 4> tau = m.inverse_dynamics(q, qd, qdd);
    const Vector<double, 4> ypi = m.regressor(q, qd, qdd) * m.parameters();
    EXPECT_LT((tau - ypi).norm(), 1e-12 * (1 + tau.norm()));
  }
}

TEST(Excitation, StaysInsideTheJointAndEffortLimits) {
  const Problem p = seed_problem();
  const Model nominal = nominal_model(p), plant = plant_model(p);
  const double range_fraction = 0.7, effort_fraction = 0.6;
  const FourierExcitation ex =
      design_fourier_excitation(nominal, 4.0, 3, 7, range_fraction, effort_fraction);
  const auto& lim = p.robot.limits;
  Vector<double, 4> peak_nominal = Vector<double, 4>::Zero(), peak_plant = peak_nominal;
  for (int k = 0; k <= 4000; ++k) {  // 10 times finer than the design's grid
    const PathSample<4> s = ex.evaluate(k * 1e-3);
    for (int i = 0; i < 4; ++i) {
      // Inside the central range_fraction of each joint range. The design measures the
      // peak on a 400-point grid (spacing T/400); between grid points a peak can rise by
      // (ω_max T/400)²/8 = (3·2π/4 · 0.01)²/8 ≈ 2.8e-4 relative, hence the 1e-3.
      const double centre = 0.5 * (lim.lower[i] + lim.upper[i]);
      EXPECT_LE(std::abs(s.position(i) - centre),
                0.5 * range_fraction * (lim.upper[i] - lim.lower[i]) * (1 + 1e-3))
          << i << " " << s.position(i);
    }
    peak_nominal = peak_nominal.cwiseMax(
        nominal.inverse_dynamics(s.position, s.velocity, s.acceleration).cwiseAbs());
    peak_plant = peak_plant.cwiseMax(
        plant.inverse_dynamics(s.position, s.velocity, s.acceleration).cwiseAbs());
  }
  for (int i = 0; i < 4; ++i) {
    // The design holds the nominal torque under effort_fraction of τmax on its 400-point
    // grid; between its points the peak may rise a little (2 % allowed).
    EXPECT_LE(peak_nominal(i), 1.02 * effort_fraction * lim.effort[i]) << i;
    // The plant, 5 kg heavier, still needs less than the actuators give.
    EXPECT_LE(peak_plant(i), lim.effort[i]) << i;
  }
}

// The generated log holds q, q̇ and τ only; q̈ comes from central differences of q̇, whose
// error is h² q⁽⁴⁾/6. Noiseless data therefore recover the truth up to that error, which must
// fall by 4 when the step halves (second order).
TEST(Identification, NoiselessDataRecoverTheTruthToSecondOrderInTheStep) {
  const auto error_at = [](double step, double* validation_rms) {
    Problem p = quick_problem();
    p.simulation.step = step;
    IdentificationSection s = p.identification;
    s.noise_q.setZero();
    s.noise_tau.setZero();
    s.physically_consistent = false;
    const IdentificationReport r = identify(p, s, "", false);
    const BaseVector truth = Model::base_parameters(p.robot.scara, p.plant_payload);
    // Ceres (started at the nominal model) and QR solve the same linear problem.
    EXPECT_LT(relative_norm(r.estimate.pi, r.baseline.pi, false), 1e-9);
    *validation_rms = r.validation_rms_torque.maxCoeff();
    return relative_norm(r.baseline.pi, truth, false);
  };
  double rms_coarse = 0.0, rms_fine = 0.0;
  const double coarse = error_at(1e-3, &rms_coarse), fine = error_at(5e-4, &rms_fine);
  // Observed 8.3e-6 at h = 1 ms, 2.1e-6 at 0.5 ms (ratio 3.97); the bound leaves a factor 3.
  EXPECT_LT(coarse, 2.5e-5);
  // Second order: ratio 4; [3, 5.5] leaves room for the h⁴ term.
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.5);
  // The prediction error on the validation run (observed 1.44e-3 and 3.6e-4 N m) falls as h².
  EXPECT_LT(rms_coarse, 5e-3);
  EXPECT_GT(rms_coarse / rms_fine, 3.0);
}

// The same log through the zero-phase filter (the path of noisy encoders) with exact q:
// the filter and the second differences of q are what limit the accuracy.
TEST(Identification, FilteredDerivativesOfExactLogRecoverTheTruth) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q = Vec4::Constant(1e-12);  // takes the filter path; negligible noise
  s.noise_tau.setZero();
  s.physically_consistent = false;
  const IdentificationReport r = identify(p, s, "", false);
  const BaseVector truth = Model::base_parameters(p.robot.scara, p.plant_payload);
  // Observed 1.0e-5: the 20 Hz Butterworth passes the excitation's harmonics (≤ 0.75 Hz)
  // with gain 1/(1+(0.75/20)⁴) ≈ 1 − 2e-6 and filters τ alike; the second difference of q
  // adds h² q⁽⁴⁾/12. The bound leaves a factor 5.
  EXPECT_LT(relative_norm(r.baseline.pi, truth, true), 5e-5);
}

TEST(Identification, CeresMatchesQrOnCleanData) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();  // exact encoders, noisy torques
  s.physically_consistent = false;
  const IdentificationReport r = identify(p, s, "", false);
  // Ceres starts at the nominal model (no payload), far from the solution: its cost there
  // is orders of magnitude above the final one (observed 6e31×: the compressed residual
  // R π − z vanishes at the solution up to round-off, 7 iterations), so the agreement below
  // is Ceres' own work, not its starting point.
  EXPECT_GT(r.estimate.initial_cost, 1e3 * r.estimate.final_cost);
  EXPECT_GT(r.estimate.iterations, 1);
  // A linear least-squares problem has one minimiser: both solvers reach it to the
  // solvers' tolerances (Ceres' are 1e-14 relative; observed 9e-16).
  EXPECT_LT((r.estimate.pi - r.baseline.pi).norm(), 1e-9 * r.baseline.pi.norm());
  for (int i = 0; i < Model::kNumBaseParameters; ++i)
    EXPECT_NEAR(r.estimate.std_dev(i), r.baseline.std_dev(i), 1e-6 * r.baseline.std_dev(i) + 1e-15);
}

// Spec §8: a model identified from data brings the controllers close to the exact-model
// result, far from the nominal one. "Close": within 5 % of the nominal model's excess cost
// over the exact one (observed 8e-6 of it with the seed's noise, for both controllers).
TEST(Identification, ControlOnTheIdentifiedModelComesCloseToTheExactModel) {
  const Problem p = seed_problem();
  const IdentificationReport r = identify(p, p.identification, "", true);
  ASSERT_EQ(r.closed_loop.size(), 2u);
  for (const ClosedLoopComparison& c : r.closed_loop) {
    ASSERT_GT(c.nominal, 2.0 * c.exact) << c.controller;  // the payload matters
    EXPECT_LT(std::abs(c.identified - c.exact), 0.05 * (c.nominal - c.exact)) << c.controller;
    // Joint 3 carries the payload's weight: its error shrinks likewise.
    EXPECT_LT(c.identified_max_error(2), c.exact_max_error(2) +
                                             0.05 * (c.nominal_max_error(2) - c.exact_max_error(2)))
        << c.controller;
  }
}

TEST(Identification, ErrorShrinksAsTheDataGrow) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();  // torque noise alone: the estimate is unbiased, its spread ∝ 1/√N
  s.noise_tau = Vec4::Constant(0.2);
  const BaseVector truth = Model::base_parameters(p.robot.scara, p.plant_payload);
  double previous = 1e9;
  for (double duration : {2.0, 8.0, 32.0}) {
    s.duration = duration;
    const IdentificationData d = generate_identification_data(p, s, duration, 11);
    EstimationSettings es;
    es.torque_sigma = s.noise_tau;
    const EstimationResult r = estimate_least_squares(nominal_model(p), d, es);
    const double err = relative_norm(r.pi, truth, true);
    EXPECT_LT(err, 0.7 * previous) << duration;
    previous = err;
  }
}

TEST(Identification, RobustLossRejectsOutliers) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();
  s.noise_tau = Vec4::Constant(0.05);
  IdentificationData d = generate_identification_data(p, s, 4.0, 5);
  std::mt19937 rng(8);
  std::uniform_int_distribution<std::size_t> pick(0, d.size() - 1);
  for (int k = 0; k < 80; ++k) d.tau[pick(rng)](k % 4) += (k % 2 ? 40.0 : -25.0);  // 2 % of rows
  const BaseVector truth = Model::base_parameters(p.robot.scara, p.plant_payload);
  EstimationSettings es;
  es.torque_sigma = s.noise_tau;
  const double plain = relative_norm(estimate_ceres(nominal_model(p), d, es).pi, truth, true);
  es.loss = RobustLoss::kHuber;
  es.loss_scale = 3.0;
  const double huber = relative_norm(estimate_ceres(nominal_model(p), d, es).pi, truth, true);
  es.loss = RobustLoss::kCauchy;
  const double cauchy = relative_norm(estimate_ceres(nominal_model(p), d, es).pi, truth, true);
  EXPECT_GT(plain, 1e-2);
  EXPECT_LT(huber, 0.2 * plain);
  EXPECT_LT(cauchy, 0.05 * plain);
}

TEST(Identification, PhysicallyConsistentEstimateKeepsBoundsAndPositiveInertia) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_tau = Vec4::Constant(0.5);  // noisy enough that tiny friction terms go negative
  s.physically_consistent = true;
  const IdentificationReport r = identify(p, s, "", false);
  EXPECT_GE(r.estimate.pi.minCoeff(), 0.0);
  EXPECT_TRUE(r.estimate.physically_consistent);
  EXPECT_TRUE(inertia_positive_definite(nominal_model(p), r.estimate.pi));
  EXPECT_LT(r.baseline.pi.minCoeff(), 0.0) << "the unconstrained baseline should dip below zero";
}

TEST(ModelFile, RoundTripAndRejectsAnIndefiniteInertia) {
  const Problem p = seed_problem();
  const Model truth = plant_model(p);
  const std::string path = ::testing::TempDir() + "robotune_model.yaml";
  const BaseVector sd = BaseVector::Constant(0.01);
  write_model_file(path, truth, &sd, "test");
  const Model back = load_model_file(path, p.robot.limits);
  EXPECT_LT((back.parameters() - truth.parameters()).norm(), 1e-12 * truth.parameters().norm());
  std::string text;
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::size_t at = text.find("  b22: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "  b22: 0.1");  // b11 b22 < b12²
  std::ofstream(path) << text;
  try {
    load_model_file(path, p.robot.limits);
    FAIL() << "an indefinite B̂ must be rejected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos) << e.what();
  }
}

// One SIGINT or SIGTERM ends the SCARA's Ceres fit within an iteration with Interrupted
// (status 130 in the CLI) instead of letting it run to its end.
TEST(Identification, AStopRequestEndsTheCeresFitWithInterrupted) {
  struct ClearStop {
    ~ClearStop() { clear_stop(); }
  } clear_at_exit;
  Problem p = quick_problem();
  const IdentificationData d = generate_identification_data(p, p.identification, 1.0, 5);
  EstimationSettings es;
  es.torque_sigma = p.identification.noise_tau;
  request_stop();
  try {
    estimate_ceres(nominal_model(p), d, es);
    ADD_FAILURE() << "the Ceres fit ran on after a stop request";
  } catch (const Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("identification (the Ceres fit) interrupted by"), std::string::npos) << e.what();
  }
  clear_stop();
  EXPECT_TRUE(estimate_ceres(nominal_model(p), d, es).success);
}

std::string write_log(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string load_error(const std::string& path, std::size_t min_samples = 1) {
  try {
    load_data_csv(path, min_samples);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DataLog, BadLogsNameTheRowAndColumn) {
  const std::string header = "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4\n";
  const std::string good = "0,0,0,0.5,0,1,1,1,1\n0.001,0,0,0.5,0,1,1,1,1\n";
  EXPECT_EQ(load_error(write_log("ok.csv", header + good)), "");
  EXPECT_NE(load_error(write_log("nocol.csv", "t,q1,q2,q3,tau1,tau2,tau3,tau4\n0,0,0,0,1,1,1,1\n"))
                .find("missing column 'q4'"), std::string::npos);
  std::string msg = load_error(write_log("nan.csv", header + good + "0.002,0,nan,0.5,0,1,1,1,1\n"));
  EXPECT_NE(msg.find(":4: column 'q2' = 'nan'"), std::string::npos) << msg;
  msg = load_error(write_log("inf.csv", header + good + "0.002,0,0,0.5,0,1,1,inf,1\n"));
  EXPECT_NE(msg.find(":4: column 'tau3'"), std::string::npos) << msg;
  msg = load_error(write_log("time.csv", header + good + "0.001,0,0,0.5,0,1,1,1,1\n"));
  EXPECT_NE(msg.find(":4: column 't'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("increase"), std::string::npos) << msg;
  msg = load_error(write_log("few.csv", header + good), 52);
  EXPECT_NE(msg.find("too few"), std::string::npos) << msg;
  msg = load_error(write_log("short.csv", header + good + "0.002,0,0\n"));
  EXPECT_NE(msg.find(":4: 3 columns"), std::string::npos) << msg;
  EXPECT_NE(load_error(write_log("empty.csv", "")).find("empty"), std::string::npos);
  EXPECT_NE(load_error("/nonexistent/log.csv").find("cannot open"), std::string::npos);
  EXPECT_NE(load_error(write_log("half.csv", "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,qd1\n"))
                .find("qd1..qd4"), std::string::npos);
}

// Gain of the forward-backward 2nd-order Butterworth at frequency f: the bilinear design
// with prewarped cutoff has |H|² = 1/(1 + Ω⁴), Ω = tan(π f / fs) / tan(π fc / fs), and running
// it twice squares |H| and cancels the phase.
double zero_phase_gain(double f, double fc, double fs) {
  const double w = std::tan(kPi * f / fs) / std::tan(kPi * fc / fs);
  return 1.0 / (1.0 + std::pow(w, 4));
}

// A SCARA log's position that leaves the line through its neighbours by more than an arm
// moves (the chain logs' check, JointLogFile.APositionJumpWithoutATimeGapIsAnErrorNamingTheRow)
// is an error naming the row and column: before, the filter smeared it into q̇ and q̈.
TEST(DataLog, APositionJumpIsAnErrorNamingTheRowAndColumn) {
  // 2 s at 1 kHz of smooth motion (|q̈| ≤ 40 rad/s², d3 in m), 1e-5 of encoder noise; a
  // glitch of glitch_q1 on q1 at the rows `at` (default: row 800, line 802 of the file).
  auto log = [](double glitch_q1, double glitch_q3, double step_q1, bool gap, std::vector<int> at = {800}) {
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 1e-5);
    std::ostringstream s;
    s.precision(12);
    s << "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,qd1,qd2,qd3,qd4,qdd1,qdd2,qdd3,qdd4\n";
    double t = 0.0;
    for (int k = 0; k < 2000; ++k) {
      t += (gap && k == 1200) ? 0.010 : 0.001;
      double q1 = std::sin(6.0 * t) + noise(rng), q2 = 0.5 * std::cos(4.0 * t) + noise(rng);
      double q3 = 0.1 + 0.05 * std::sin(3.0 * t) + noise(rng), q4 = std::sin(2.0 * t) + noise(rng);
      if (std::find(at.begin(), at.end(), k) != at.end()) q1 += glitch_q1;  // line k + 2 of the file
      if (k == 1500) q3 += glitch_q3;  // line 1502
      if (k >= 1200) q1 += step_q1;    // between lines 1201 and 1202
      s << t << "," << q1 << "," << q2 << "," << q3 << "," << q4 << ",1,1,1,1,0,0,0,0,0,0,0,0\n";
    }
    return s.str();
  };
  EXPECT_EQ(load_error(write_log("smooth.csv", log(0.0, 0.0, 0.0, false))), "");
  std::string msg = load_error(write_log("glitch.csv", log(0.05, 0.0, 0.0, false)));
  EXPECT_NE(msg.find("glitch.csv:802: column 'q1': the position"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rad off the line through rows 801 and 803"), std::string::npos) << msg;
  msg = load_error(write_log("d3.csv", log(0.0, 0.004, 0.0, false)));
  EXPECT_NE(msg.find("d3.csv:1502: column 'q3'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(" m off the line"), std::string::npos) << msg;  // d3 is prismatic: metres
  EXPECT_NE(msg.find("unwrap the column"), std::string::npos) << msg;
  msg = load_error(write_log("step.csv", log(0.0, 0.0, 0.02, false)));
  EXPECT_NE(msg.find("step.csv:1201: column 'q1': the position jumps from"), std::string::npos) << msg;
  EXPECT_NE(msg.find("to row 1202"), std::string::npos) << msg;
  // Below the 1 mrad floor, and a step across a time gap, load.
  EXPECT_EQ(load_error(write_log("small.csv", log(5e-4, 0.0, 0.0, false))), "");
  EXPECT_EQ(load_error(write_log("gap.csv", log(0.0, 0.0, 0.05, true))), "");
  const auto glitch_size = [](const std::string& m) {  // "the position X rad is SIZE rad off the line"
    const std::size_t at = m.find(" rad is ");
    return at == std::string::npos ? -1.0 : std::stod(m.substr(at + 8));
  };
  // A glitch on the first row, on the second, on the first after the gap (row 1200, line
  // 1202) and on the last before it (line 1201) is reported at its own row, as a glitch of
  // its own size: the ends of the log and of its segments are checked against the line
  // through the two rows on one side.
  for (const auto& [rows, line] : std::vector<std::pair<std::vector<int>, int>>{{{0}, 2}, {{1}, 3}, {{1200}, 1202}, {{1199}, 1201}, {{1999}, 2001}}) {
    msg = load_error(write_log("end.csv", log(0.05, 0.0, 0.0, true, rows)));
    EXPECT_NE(msg.find("end.csv:" + std::to_string(line) + ": column 'q1': the position"), std::string::npos) << line << ": " << msg;
    EXPECT_NEAR(glitch_size(msg), 0.05, 1e-3) << line << ": " << msg;
  }
  // A glitch between the limit and twice it (1.5 mrad: its neighbours are off by 0.75) is
  // a glitch of 1.5 mrad at its row, not a step of twice it.
  msg = load_error(write_log("near.csv", log(0.0015, 0.0, 0.0, false)));
  EXPECT_NE(msg.find("near.csv:802: column 'q1': the position"), std::string::npos) << msg;
  EXPECT_NEAR(glitch_size(msg), 0.0015, 1e-4) << msg;
  // Glitches on every 25th row do not raise the column's scatter (the median) above them.
  std::vector<int> every25;
  for (int k = 10; k < 2000; k += 25) every25.push_back(k);
  msg = load_error(write_log("recurring.csv", log(0.05, 0.0, 0.0, false, every25)));
  EXPECT_NE(msg.find("recurring.csv:12: column 'q1': the position"), std::string::npos) << msg;
}

// The jump check's noise is the column's own, without the motion's curvature: a 3 mrad
// glitch in motion at 500 rad/s² (whose curvature alone is 8 times the noise) is caught;
// an encoder of 1.5 mrad counts with one-count dither, and two rows 10 µs apart (whose
// extrapolation multiplies the noise by 100), load.
TEST(DataLog, TheJumpChecksNoiseIsTheColumnsOwnWithoutTheMotion) {
  auto log = [](double amplitude, double count, double sigma, double glitch, bool close) {
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0.0, sigma);
    std::ostringstream s;
    s.precision(15);
    s << "t,q1,q2,q3,q4,tau1,tau2,tau3,tau4,qd1,qd2,qd3,qd4,qdd1,qdd2,qdd3,qdd4\n";
    for (int k = 0; k < 2000; ++k) {
      const double t = 0.001 * k + (close && k == 2 ? -0.00099 : 0.0);
      double q[4] = {amplitude * std::sin(6.0 * t), 0.5 * std::cos(4.0 * t), 0.1 + 0.05 * std::sin(3.0 * t), std::sin(2.0 * t)};
      for (double& v : q) {
        v += noise(rng);
        if (count > 0.0) v = count * std::round(v / count);
      }
      if (k == 1000) q[0] += glitch;
      s << t << "," << q[0] << "," << q[1] << "," << q[2] << "," << q[3] << ",1,1,1,1,0,0,0,0,0,0,0,0\n";
    }
    return s.str();
  };
  const std::string msg = load_error(write_log("fast.csv", log(500.0 / 36.0, 0.0, 1e-5, 0.003, false)));
  EXPECT_NE(msg.find("fast.csv:1002: column 'q1': the position"), std::string::npos) << msg;
  EXPECT_EQ(load_error(write_log("fast_clean.csv", log(500.0 / 36.0, 0.0, 1e-5, 0.0, false))), "");
  for (const double sigma : {1e-5, 1e-4, 3e-4})
    EXPECT_EQ(load_error(write_log("coarse.csv", log(1.0, 0.0015, sigma, 0.0, false))), "") << sigma;
  EXPECT_EQ(load_error(write_log("close.csv", log(1.0, 0.0, 5e-5, 0.0, true))), "");
}

TEST(DataLog, ZeroPhaseLowpassHasTheButterworthGainAndNoPhaseShift) {
  const double fs = 1000.0, fc = 20.0;
  for (double f : {2.0, 10.0, 20.0, 40.0}) {
    std::vector<double> x(4000);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * kPi * f * k / fs + 0.3);
    const std::vector<double> y = zero_phase_lowpass(x, fc, fs);
    ASSERT_EQ(y.size(), x.size());
    const double g = zero_phase_gain(f, fc, fs);  // 0.5 at the cutoff
    double worst = 0.0;
    for (std::size_t k = 1000; k < 3000; ++k) worst = std::max(worst, std::abs(y[k] - g * x[k]));
    // Away from the ends the output is g·x to round-off (observed ≤ 2.6e-14); a phase lag
    // of one sample would show as 2π f g / fs ≥ 6e-3.
    EXPECT_LT(worst, 1e-12) << f << " Hz";
  }
}

TEST(DataLog, EstimatedDerivativesOfSinusoidsMatchTheAnalyticOnes) {
  const double fs = 1000.0, fc = 20.0, h = 1.0 / fs;
  IdentificationData d;
  const Vector<double, 4> f(0.5, 1.0, 2.0, 3.0), amp(1.0, 0.5, 0.1, 2.0);
  const std::size_t n = 5000;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k * h;
    Vector<double, 4> q, tau;
    for (int i = 0; i < 4; ++i) {
      q(i) = amp(i) * std::sin(2 * kPi * f(i) * t);
      tau(i) = std::cos(2 * kPi * f(i) * t);
    }
    d.t.push_back(t);
    d.q.push_back(q);
    d.tau.push_back(tau);
  }
  estimate_derivatives(d, fc);
  // The filter's two edges, 2 / fc seconds each, are dropped.
  const std::size_t trim = static_cast<std::size_t>(std::ceil(2.0 * fs / fc));
  ASSERT_EQ(d.size(), n - 2 * trim);
  EXPECT_NEAR(d.t.front(), trim * h, 1e-12);
  for (int i = 0; i < 4; ++i) {
    const double w = 2 * kPi * f(i), g = zero_phase_gain(f(i), fc, fs);
    double eq = 0, eqd = 0, eqdd = 0, etau = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      const double t = d.t[k];
      eq = std::max(eq, std::abs(d.q[k](i) - g * amp(i) * std::sin(w * t)));
      eqd = std::max(eqd, std::abs(d.qd[k](i) - g * amp(i) * w * std::cos(w * t)));
      eqdd = std::max(eqdd, std::abs(d.qdd[k](i) + g * amp(i) * w * w * std::sin(w * t)));
      etau = std::max(etau, std::abs(d.tau[k](i) - g * std::cos(w * t)));
    }
    // Central differences have the relative truncation errors (ωh)²/6 for q̇ and (ωh)²/12
    // for q̈ (observed to 4 digits: 5.92e-5 and 2.96e-5 at 3 Hz); the bounds add 10 % and the
    // filter's residue at the kept ends (observed ≤ 3e-8 relative in q, 1.6e-6 in τ).
    const double wh2 = (w * h) * (w * h);
    EXPECT_LT(eq, 1e-7 * amp(i)) << i;
    EXPECT_LT(eqd, (1.1 * wh2 / 6.0 + 1e-7) * amp(i) * w) << i;
    EXPECT_LT(eqdd, (1.1 * wh2 / 12.0 + 1e-7) * amp(i) * w * w) << i;
    EXPECT_LT(etau, 1e-5) << i;
  }
}

TEST(DataLog, CentralDifferencesOfLoggedVelocityAreSecondOrder) {
  auto worst_error = [](double h) {
    IdentificationData d;
    const double w = 2 * kPi * 1.5;
    for (int k = 0; k * h <= 2.0; ++k) {
      const double t = k * h;
      d.t.push_back(t);
      d.q.push_back(Vector<double, 4>::Constant(-std::cos(w * t) / w));
      d.qd.push_back(Vector<double, 4>::Constant(std::sin(w * t)));
      d.tau.push_back(Vector<double, 4>::Zero());
    }
    const std::size_t n = d.size();
    differentiate_logged_velocity(d);
    EXPECT_EQ(d.size(), n - 2);  // the two ends have no centred difference
    double e = 0;
    for (std::size_t k = 0; k < d.size(); ++k)
      e = std::max(e, (d.qdd[k] - Vector<double, 4>::Constant(w * std::cos(w * d.t[k]))).cwiseAbs().maxCoeff());
    return e;
  };
  const double e1 = worst_error(1e-3), e2 = worst_error(5e-4);
  const double w = 2 * kPi * 1.5;
  EXPECT_LT(e1, 1.01 * 1e-6 * w * w * w / 6.0);  // the truncation error h² ω³ / 6 (observed 0.999996 of it)
  EXPECT_NEAR(e1 / e2, 4.0, 0.05);
}

TEST(DataLog, WrittenLogReadsBack) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();
  const IdentificationData d = generate_identification_data(p, s, 0.5, 3);
  const std::string path = ::testing::TempDir() + "robotune_data.csv";
  write_data_csv(path, d);
  const IdentificationData back = load_data_csv(path, 10);
  ASSERT_EQ(back.size(), d.size());
  ASSERT_TRUE(back.has_derivatives);
  EXPECT_EQ(back.q[17], d.q[17]);
  EXPECT_EQ(back.qdd[99], d.qdd[99]);
}

// Issue 17, classes 1 and 6: identification inputs that cannot give a fit are errors that
// name the file (or the problem key), the value and the limit, before any solver runs.
TEST(Identification, UnusableDataAreErrorsNamingTheFileKeyAndLimit) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  const IdentificationData good = generate_identification_data(p, s, 0.5, 3);

  // A log too short once the derivative filter has dropped its ends (52 rows at 1 kHz).
  IdentificationData shorter;
  for (std::size_t k = 0; k < 52; ++k) {
    shorter.t.push_back(good.t[k]);
    shorter.q.push_back(good.q[k]);
    shorter.tau.push_back(good.tau[k]);
  }
  const std::string short_path = ::testing::TempDir() + "robotune_short_log.csv";
  write_data_csv(short_path, shorter);
  std::string m = message([&] { identify(p, s, short_path, false); });
  EXPECT_NE(m.find(short_path), std::string::npos) << m;
  EXPECT_NE(m.find("52 rows leave"), std::string::npos) << m;
  EXPECT_NE(m.find("filter_cutoff = 20 Hz"), std::string::npos) << m;

  // Torques beyond what the QR can square: named with their column, time and the limit.
  IdentificationData huge = good;
  huge.tau[10](1) = 1e300;
  const std::string huge_path = ::testing::TempDir() + "robotune_huge_log.csv";
  write_data_csv(huge_path, huge);
  m = message([&] { identify(p, s, huge_path, false); });
  EXPECT_NE(m.find(huge_path), std::string::npos) << m;
  EXPECT_NE(m.find("tau2"), std::string::npos) << m;
  EXPECT_NE(m.find("1e+100"), std::string::npos) << m;

  // Generated data: a duration too short names the key; noise that overflows names it too.
  IdentificationSection brief = s;
  brief.duration = 0.005;
  m = message([&] { identify(p, brief, "", false); });
  EXPECT_NE(m.find("identification.duration = 0.005 s"), std::string::npos) << m;
  IdentificationSection loud = s;
  loud.noise_tau = Vec4::Constant(1e308);
  m = message([&] { identify(p, loud, "", false); });
  EXPECT_NE(m.find("noise_tau"), std::string::npos) << m;
  EXPECT_NE(m.find("not finite or beyond"), std::string::npos) << m;
}

}  // namespace
}  // namespace robotune
