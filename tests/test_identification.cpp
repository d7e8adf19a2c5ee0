// Identification: the regressor against the model's inverse dynamics, recovery of the
// truth from noiseless data, consistency between Ceres and QR, robustness to outliers,
// and clear errors on bad logs.

#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/identify.hpp"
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
  const Model m = nominal_model(p);
  const FourierExcitation ex = design_fourier_excitation(m, 4.0, 3, 7, 0.7, 0.6);
  const auto& lim = p.robot.limits;
  for (int k = 0; k <= 4000; ++k) {
    const PathSample<4> s = ex.evaluate(k * 1e-3);
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(lim.contains(i, s.position(i))) << i << " " << s.position(i);
    }
    // Periodic: the series repeats after one period.
    if (k % 500 == 0)
      EXPECT_LT((ex.evaluate(k * 1e-3 + 4.0).position - s.position).norm(), 1e-12);
  }
}

TEST(Identification, NoiselessDataRecoverTheTruth) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();
  s.noise_tau.setZero();
  s.physically_consistent = false;
  const IdentificationReport r = identify(p, s, "", false);
  const BaseVector truth = Model::base_parameters(p.robot.scara, p.plant_payload);
  EXPECT_LT(relative_norm(r.baseline.pi, truth, false), 1e-10);
  EXPECT_LT(relative_norm(r.estimate.pi, truth, false), 1e-10);
  for (int i = 0; i < Model::kNumBaseParameters; ++i) {  // each to 1e-8 (1e-11 absolute)
    const double tol = std::max(1e-8 * std::abs(truth(i)), 1e-11);
    EXPECT_NEAR(r.baseline.pi(i), truth(i), tol) << i;
    EXPECT_NEAR(r.estimate.pi(i), truth(i), tol) << i;
  }
  EXPECT_LT(r.validation_rms_torque.maxCoeff(), 1e-9);
}

TEST(Identification, CeresMatchesQrOnCleanData) {
  Problem p = quick_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();  // exact derivatives, noisy torques
  s.physically_consistent = false;
  const IdentificationReport r = identify(p, s, "", false);
  EXPECT_LT((r.estimate.pi - r.baseline.pi).norm(), 1e-9 * r.baseline.pi.norm());
  for (int i = 0; i < Model::kNumBaseParameters; ++i)
    EXPECT_NEAR(r.estimate.std_dev(i), r.baseline.std_dev(i), 1e-6 * r.baseline.std_dev(i) + 1e-15);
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
  es.loss = "huber";
  es.loss_scale = 3.0;
  const double huber = relative_norm(estimate_ceres(nominal_model(p), d, es).pi, truth, true);
  es.loss = "cauchy";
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

}  // namespace
}  // namespace robotune
