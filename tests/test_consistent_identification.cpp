// The physically consistent identification (issue 14, item 1): the log-Cholesky map
// against an independent test of physical realizability (the principal moments about the
// centre of mass and their triangle inequalities), the fit on a problem whose answer is
// known in closed form, and identify_chain with `consistent` on the UR5: physical on every
// link where the linear fit's model is not, the same base parameters where the data are
// rich, and Ceres started from the nominal model, away from the linear solution.

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/log_cholesky.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "support/dh_drives.hpp"

namespace robotune {
namespace {

using Link = Eigen::Matrix<double, 10, 1>;
using Ur5 = SerialChain<double, 6>;

// Independent of the pseudo-inertia: m ≥ 0 and, about the centre of mass, principal moments
// ≥ 0 that satisfy the triangle inequalities (each at most the sum of the other two). For
// m > 0 this is what a physical rigid body is (Traversaro et al. 2016).
bool realizable(const Link& pi, double tol = 1e-9) {
  const double m = pi(0);
  if (m < -tol) return false;
  Eigen::Matrix3d I;
  I << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  if (m <= tol) return pi.segment<3>(1).norm() <= tol && I.norm() <= tol;  // a massless link is nothing at all
  const Eigen::Vector3d c = pi.segment<3>(1) / m;
  const Eigen::Matrix3d Ic = I - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Ic).eigenvalues();
  const double s = tol * (1.0 + e.cwiseAbs().maxCoeff());
  return e.minCoeff() >= -s && e(0) <= e(1) + e(2) + s && e(1) <= e(0) + e(2) + s && e(2) <= e(0) + e(1) + s;
}

// A solid box a × b × c of mass m centred at c0, axes rotated by R, in link coordinates.
Link box(double m, double a, double b, double c, const Eigen::Vector3d& c0, const Eigen::Matrix3d& R) {
  const Eigen::Vector3d d(b * b + c * c, a * a + c * c, a * a + b * b);
  const Eigen::Matrix3d Ic = R * (m / 12.0 * d).asDiagonal() * R.transpose();
  const Eigen::Matrix3d I = Ic + m * (c0.squaredNorm() * Eigen::Matrix3d::Identity() - c0 * c0.transpose());
  Link pi;
  pi << m, m * c0(0), m * c0(1), m * c0(2), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

Eigen::Matrix3d rotation(double x, double y, double z) {
  return (Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// Every θ of ℝ¹⁰ is a physical body (2000 draws, wide: masses from e^-6 to e^6); a box
// goes to θ and back to 1e-12 relative; the bodies the independent test rejects — a
// negative mass, a broken triangle inequality, a centre of mass too far for the inertia —
// are rejected by physical_link, and a point mass is accepted.
TEST(LogCholesky, EveryCoordinateIsAPhysicalBodyAndABodyRoundTrips) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 2000; ++k) {
    double theta[10];
    for (double& t : theta) t = u(rng);
    const Link pi = log_cholesky_to_parameters<double>(theta);
    EXPECT_GT(pi(0), 0.0);
    EXPECT_TRUE(realizable(pi)) << pi.transpose();
    EXPECT_TRUE(physical_link(pi));
  }
  const Link b = box(2.5, 0.3, 0.1, 0.05, Eigen::Vector3d(0.1, -0.2, 0.05), rotation(0.3, -0.7, 1.1));
  ASSERT_TRUE(realizable(b));
  const Link theta = parameters_to_log_cholesky(b);
  EXPECT_LT((log_cholesky_to_parameters<double>(theta.data()) - b).norm(), 1e-12 * b.norm());

  Link negative = b;
  negative(0) = -1.0;
  Link triangle = b;  // Ixx about the centre of mass above Iyy + Izz
  triangle(4) += 0.05;
  Link far = b;  // the same inertia about O, the mass's first moment three times as far out
  far.segment<3>(1) *= 3.0;
  for (const Link& bad : {negative, triangle, far}) {
    EXPECT_FALSE(realizable(bad)) << bad.transpose();
    EXPECT_FALSE(physical_link(bad)) << bad.transpose();
  }
  Link point = Link::Zero();  // 1 kg at (0.2, 0, 0): I_O = m (|c|² 1 − c cᵀ)
  point << 1.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.04, 0.0, 0.04;
  EXPECT_TRUE(realizable(point));
  EXPECT_TRUE(physical_link(point));
  // A non-physical start is moved onto a physical body before its θ is taken.
  const Link moved = log_cholesky_to_parameters<double>(parameters_to_log_cholesky(triangle).data());
  EXPECT_TRUE(realizable(moved));
}

// With R = 1 (every parameter observed directly) and no prior, the fit is the nearest
// point of the physical set to z: z itself when z is physical (two boxes, drives > 0: to
// 1e-8, from a start elsewhere), and a physical body on the boundary when the first link
// of z is not (its triangle inequality broken) while the second link, drives included,
// stays where z puts it. A negative friction coefficient in z comes back as 0.
TEST(ConsistentFit, DirectObservationReturnsThePhysicalTargetAndProjectsTheOthers) {
  constexpr int n = 2, P = 14 * n;
  Eigen::VectorXd target(P);
  target.segment<10>(0) = box(3.0, 0.4, 0.1, 0.1, Eigen::Vector3d(0.2, 0.0, 0.0), rotation(0.0, 0.2, 0.0));
  target.segment<10>(10) = box(1.2, 0.1, 0.3, 0.05, Eigen::Vector3d(0.0, 0.1, 0.02), rotation(0.5, 0.0, -0.3));
  target.tail(4 * n) << 0.1, 0.05, 2.0, 0.8, 1.5, 0.4, 1.4, 0.35;
  Eigen::VectorXd start(P);
  start.segment<10>(0) = box(1.0, 0.2, 0.2, 0.2, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  start.segment<10>(10) = start.segment<10>(0);
  start.tail(4 * n).setConstant(0.5);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(P, P);
  using chain_identification_detail::fit_consistent;
  const auto exact = fit_consistent(R, target, 0.0, P, n, start, start, 0.0);
  EXPECT_LT((exact.parameters - target).cwiseAbs().maxCoeff(), 1e-8) << exact.solver_report;
  EXPECT_TRUE(exact.nonphysical_links.empty());
  EXPECT_GT(exact.initial_cost, 1e6 * exact.final_cost);

  Eigen::VectorXd bad = target;
  bad(4) += 0.2;       // link 1: Ixx about the centre of mass above Iyy + Izz
  bad(10 * n + 5) = -0.3;  // link 2's viscous friction below 0
  ASSERT_FALSE(realizable(bad.segment<10>(0)));
  const auto projected = fit_consistent(R, bad, 0.0, P, n, start, start, 0.0);
  EXPECT_TRUE(projected.nonphysical_links.empty());
  EXPECT_TRUE(realizable(projected.parameters.segment<10>(0)));
  // A projection ends on the boundary, where log-Cholesky coordinates go to infinity: the
  // solver gets there slowly, and the other link settles within 1e-2 (observed 3.4e-3).
  EXPECT_LT((projected.parameters.segment<10>(10) - target.segment<10>(10)).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_NEAR(projected.parameters(10 * n + 5), 0.0, 1e-12);
  EXPECT_GT((projected.parameters.segment<10>(0) - bad.segment<10>(0)).norm(), 1e-3);  // it had to move

  EXPECT_THROW(fit_consistent(R, target, 0.0, P, n, start, start, -1.0), Error);
  EXPECT_THROW(fit_consistent(R.topRows(P - 1), target, 0.0, P, n, start, start, 0.0), Error);
}

// One SIGINT or SIGTERM ends the fits within a Ceres iteration (their callback) with
// Interrupted, which the CLI maps to status 130: before, identify ran each fit to its end
// and stopped only at the commit of its outputs.
TEST(ConsistentFit, AStopRequestEndsTheFitsWithInterrupted) {
  struct ClearStop {
    ~ClearStop() { clear_stop(); }
  } clear_at_exit;
  constexpr int n = 1, P = 14 * n;
  Eigen::VectorXd target(P), start(P);
  target.head<10>() = box(3.0, 0.4, 0.1, 0.1, Eigen::Vector3d(0.2, 0.0, 0.0), rotation(0.0, 0.2, 0.0));
  start.head<10>() = box(1.0, 0.2, 0.2, 0.2, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  target.tail(4 * n).setConstant(0.3);
  start.tail(4 * n).setConstant(0.5);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(P, P);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  chain_identification_detail::RowMatrix W(200, 5);
  Eigen::VectorXd y(200);
  for (Eigen::Index r = 0; r < W.rows(); ++r) {
    for (Eigen::Index c = 0; c < W.cols(); ++c) W(r, c) = g(rng);
    y(r) = W.row(r).sum() + 0.01 * g(rng);
  }
  using chain_identification_detail::fit_base_parameters;
  using chain_identification_detail::fit_consistent;
  request_stop();
  try {
    fit_consistent(R, target, 0.0, P, n, start, start, 0.0);
    ADD_FAILURE() << "the consistent fit ran on after a stop request";
  } catch (const Interrupted& e) {
    EXPECT_NE(std::string(e.what()).find("identification (the physically consistent fit) interrupted by"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_base_parameters(W, y, 1, RobustLoss::kHuber, 1.0), Interrupted);
  clear_stop();
  EXPECT_LT((fit_consistent(R, target, 0.0, P, n, start, start, 0.0).parameters - target).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((fit_base_parameters(W, y, 1, RobustLoss::kHuber, 1.0).estimate.array() - 1.0).abs().maxCoeff(), 0.01);
  // Two equal columns: UnexcitedParameters with the rank (identify_chain_from_log makes it an
  // input error naming the log; generated data keep it, a NumericalFailure, exit 1).
  chain_identification_detail::RowMatrix twin = W;
  twin.col(4) = twin.col(1);
  try {
    fit_base_parameters(twin, y, 1, RobustLoss::kHuber, 1.0);
    ADD_FAILURE() << "a rank-deficient W was fitted";
  } catch (const chain_identification_detail::UnexcitedParameters& e) {
    EXPECT_EQ(e.rank, 4);
    EXPECT_EQ(e.columns, 5);
    EXPECT_NE(std::string(e.what()).find("a longer period, more harmonics"), std::string::npos) << e.what();
  }
}

Ur5 ur5_with_drives() { return Ur5(testing::dh_with_drives("ur5.yaml")); }

Ur5 plant_of(const Ur5& nominal) {
  return nominal.with_payload(3.0, Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Matrix3d::Identity() * 0.01);
}

// The default excitation and noise (σ_τ = 0.05 N m, encoders 1e-6 rad): the consistent
// model is physical on every link, its base parameters lie within 3 standard deviations of
// the linear fit's on the well-excited ones, and it validates at the torque noise as the
// linear fit does (RMS within [0.9, 1.2] σ). Ceres starts at the nominal model, which
// misses the 3 kg payload: its initial cost is far above the final one.
TEST(ConsistentIdentification, RichDataGivesAPhysicalModelWithTheLinearFitsBaseParameters) {
  const Ur5 nominal = ur5_with_drives();
  ChainIdentificationSettings s;
  s.consistent = true;
  const ChainIdentification<Ur5> r = identify_chain(plant_of(nominal), nominal, s);
  ASSERT_TRUE(r.consistent);
  EXPECT_TRUE(r.physically_consistent) << r.consistent_report;
  for (int l = 0; l < 6; ++l) EXPECT_TRUE(realizable(Eigen::VectorXd(r.model.parameters()).segment<10>(10 * l))) << l;
  for (int i = 0; i < r.base.rank; ++i)
    if (r.well_excited(i)) EXPECT_LT(std::abs(r.consistent_shift(i)), 3.0) << r.base.names[static_cast<std::size_t>(i)];
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << j;
    EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << j;
  }
  EXPECT_GT(r.consistent_initial_cost, 100.0 * r.consistent_final_cost) << r.consistent_report;
  EXPECT_GT(r.consistent_iterations, 2);
  EXPECT_LT(r.consistent_residual_rms, 1.05 * r.residual_rms);
}

// Poorly excited data — one harmonic, 1.5 s, ten times the torque noise — leave base
// parameters the linear fit gets badly wrong, and its model (the minimum-norm change of the
// nominal parameters) is not a physical body on some link. The consistent fit on the same
// data is physical on every link, and predicts the held-out torque no worse.
TEST(ConsistentIdentification, PoorlyExcitedDataGiveANonPhysicalLinearModelAndAPhysicalConsistentOne) {
  const Ur5 nominal = ur5_with_drives();
  ChainIdentificationSettings s;
  s.harmonics = 1;
  s.duration = 1.5;
  s.noise_tau = Eigen::VectorXd::Constant(6, 0.5);
  const ChainIdentification<Ur5> linear = identify_chain(plant_of(nominal), nominal, s);
  EXPECT_FALSE(linear.physically_consistent);
  EXPECT_FALSE(linear.linear_nonphysical_links.empty());
  s.consistent = true;
  const ChainIdentification<Ur5> r = identify_chain(plant_of(nominal), nominal, s);
  EXPECT_EQ(r.linear_nonphysical_links, linear.linear_nonphysical_links);  // the same data, the same linear fit
  EXPECT_TRUE(r.physically_consistent) << r.consistent_report;
  for (int l = 0; l < 6; ++l) EXPECT_TRUE(realizable(Eigen::VectorXd(r.model.parameters()).segment<10>(10 * l))) << l;
  for (int j = 0; j < 6; ++j) EXPECT_LT(r.validation_rms_torque(j), 1.1 * linear.validation_rms_torque(j)) << j;
}

// The friction fits. Plant: symmetric Coulomb friction (F_c+ = F_c−) and a torque offset on
// every joint (a bias of the logged torque). `coulomb` (F_v, one F_c, an offset per joint)
// recovers each offset within 4 of its standard deviations and validates at the torque
// noise, linear and consistent; `viscous` on a plant without Coulomb friction holds the
// Coulomb parameters at 0 and validates at the noise too.
TEST(ConsistentIdentification, CoulombFrictionAndTorqueOffsetsAreFittedWithTheInertia) {
  ChainDescription d = testing::dh_with_drives("ur5.yaml");
  for (JointDescription& j : d.joints) j.friction.coulomb_negative = j.friction.coulomb;  // symmetric
  const Ur5 nominal(d);
  Eigen::VectorXd offset(6);
  offset << 0.8, -0.5, 0.3, 0.2, -0.1, 0.05;
  ChainIdentificationSettings s;
  s.friction = FrictionFit::kCoulomb;
  s.torque_offset = offset;
  for (const bool consistent : {false, true}) {
    s.consistent = consistent;
    const ChainIdentification<Ur5> r = identify_chain(plant_of(nominal), nominal, s);
    ASSERT_EQ(r.offset.size(), 6) << consistent;
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(r.offset(j), offset(j), 4.0 * r.offset_std_dev(j)) << consistent << " joint " << j;
      EXPECT_GT(r.validation_rms_torque(j), 0.9 * 0.05) << consistent << " joint " << j;
      EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << consistent << " joint " << j;
    }
    if (consistent) EXPECT_TRUE(r.physically_consistent) << r.consistent_report;
    const Eigen::VectorXd pi = r.model.parameters();
    EXPECT_LT((pi.segment(72, 6) - pi.segment(78, 6)).cwiseAbs().maxCoeff(), 1e-12);  // F_c+ = F_c−
  }
  for (auto& j : d.joints) j.friction.coulomb = j.friction.coulomb_negative = 0.0;
  const Ur5 smooth(d);
  ChainIdentificationSettings v;
  v.friction = FrictionFit::kViscous;
  const ChainIdentification<Ur5> r = identify_chain(plant_of(smooth), smooth, v);
  EXPECT_EQ(r.offset.size(), 0);
  const Eigen::VectorXd pi = r.model.parameters();
  EXPECT_EQ(pi.segment(72, 12).cwiseAbs().maxCoeff(), 0.0);
  for (int j = 0; j < 6; ++j) EXPECT_LT(r.validation_rms_torque(j), 1.2 * 0.05) << j;
}

TEST(ConsistentIdentification, ANegativePriorWeightIsAnErrorNamingTheKey) {
  const Ur5 nominal = ur5_with_drives();
  ChainIdentificationSettings s;
  s.consistent = true;
  s.prior_weight = -1.0;
  try {
    identify_chain(plant_of(nominal), nominal, s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("identification.prior_weight = -1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace robotune
