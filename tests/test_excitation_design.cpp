// The optimized excitation (issue 14, item 3) on the Panda problem's robot: at rest at its
// start and end, inside every limit on a grid ten times finer than the design's, its
// criterion against an independent SVD of the stacked regressor, better conditioned than the
// median of random draws, and its file read back.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/excitation_design.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune {
namespace {

const std::string kPanda = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml";

SerialChain<double> panda() {
  const Problem p = load_problem(kPanda);
  return SerialChain<double>(p.robot.file->chain);
}

// The problem's acceleration limits (Franka's published ones; the robot file has none).
ExcitationDesignSettings panda_settings() {
  ExcitationDesignSettings s;
  s.acceleration_limit = load_problem(kPanda).chain.id_acceleration_limit;
  return s;
}

const ExcitationDesign& panda_design() {
  static const ExcitationDesign d = design_optimal_excitation(panda(), panda_settings());
  return d;
}

// At rest at t = 0 and at the period (analytic derivatives); inside range_fraction of the
// half range and of the velocity limit, the acceleration limit and effort_fraction of the
// effort limit on 10 000 points a period; the shares it reports are those it uses.
TEST(ExcitationDesign, StartsAndEndsAtRestInsideEveryLimit) {
  const SerialChain<double> robot = panda();
  const ExcitationDesign& d = panda_design();
  const FourierExcitationCoefficients& x = d.excitation;
  ASSERT_EQ(x.joints(), 7);
  ASSERT_EQ(x.harmonics(), 3);
  Eigen::VectorXd q, qd, qdd;
  for (double t : {0.0, x.period, 2.0 * x.period}) {
    x.evaluate(t, q, qd, qdd);
    EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12) << t;
    EXPECT_LT(qdd.cwiseAbs().maxCoeff(), 1e-11) << t;
  }
  const auto& lim = robot.joint_limits();
  const Eigen::VectorXd acc = panda_settings().acceleration_limit;
  ASSERT_EQ(acc.size(), 7);
  Eigen::VectorXd worst = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < 10000; ++k) {
    x.evaluate(x.period * k / 10000.0, q, qd, qdd);
    const Eigen::VectorXd tau = robot.inverse_dynamics<double>(q, qd, qdd);
    for (int i = 0; i < 7; ++i) {
      const double half = 0.5 * (lim.upper[i] - lim.lower[i]) * 0.7;
      worst(0) = std::max(worst(0), std::abs(q(i) - 0.5 * (lim.upper[i] + lim.lower[i])) / half);
      worst(1) = std::max(worst(1), std::abs(qd(i)) / (0.7 * lim.velocity[i]));
      worst(2) = std::max(worst(2), std::abs(qdd(i)) / acc(i));
      worst(3) = std::max(worst(3), std::abs(tau(i)) / (0.6 * lim.effort[i]));
    }
  }
  for (int c = 0; c < 4; ++c) EXPECT_LE(worst(c), 1.0) << c;
  // It uses its allowance: some limit binds on every joint.
  for (int i = 0; i < 7; ++i)
    EXPECT_GT(std::max({d.position_share(i), d.velocity_share(i), d.acceleration_share(i), d.effort_share(i)}), 0.9) << i;
}

// The criterion is the 2-norm condition number of the stacked base regressor with unit-norm
// columns: here against Eigen's JacobiSVD of that matrix built independently.
TEST(ExcitationDesign, CriterionIsTheConditionNumberOfTheStackedRegressor) {
  const SerialChain<double> robot = panda();
  const BaseParameterSet base = compute_base_parameters(robot);
  const FourierExcitationCoefficients& x = panda_design().excitation;
  const int grid = 100;
  Eigen::MatrixXd W(grid * 7, base.rank);
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < grid; ++k) {
    x.evaluate(x.period * k / grid, q, qd, qdd);
    W.middleRows(7 * k, 7) = base.base_regressor(robot.regressor<double>(q, qd, qdd));
  }
  for (Eigen::Index c = 0; c < W.cols(); ++c) W.col(c).normalize();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
  const double cond = sv(0) / sv(sv.size() - 1);
  EXPECT_NEAR(excitation_criterion(robot, base, x, grid, ExcitationCriterion::kCond), cond, 1e-6 * cond);
  EXPECT_NEAR(panda_design().condition_number, cond, 1e-6 * cond);
}

// With identification.friction viscous or coulomb the criterion takes the columns that fit
// takes: here built from the full regressor by hand (π's Coulomb entries F_c+ᵢ at 12 n + i,
// F_c−ᵢ at 13 n + i): viscous drops them, coulomb puts their sum (one symmetric coefficient)
// and a unit torque offset per joint in their place. A short design reports as many
// parameters and the criterion of its own excitation.
TEST(ExcitationDesign, TheCriterionsColumnsAreThoseTheFrictionChoiceFits) {
  const SerialChain<double> robot = panda();
  const int n = 7;
  const BaseParameterSet base = compute_base_parameters(robot);
  const FourierExcitationCoefficients& x = panda_design().excitation;
  std::vector<int> kept;
  for (int c : base.columns)
    if (c < 12 * n) kept.push_back(c);
  ASSERT_EQ(base.rank - static_cast<int>(kept.size()), 2 * n);  // every F_c± is a base parameter here
  const int grid = 100, viscous = static_cast<int>(kept.size()), coulomb = viscous + 2 * n;
  Eigen::MatrixXd Wv(grid * n, viscous), Wc = Eigen::MatrixXd::Zero(grid * n, coulomb);
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < grid; ++k) {
    x.evaluate(x.period * k / grid, q, qd, qdd);
    const auto Y = robot.regressor<double>(q, qd, qdd);
    for (int c = 0; c < viscous; ++c) Wv.block(n * k, c, n, 1) = Y.col(kept[static_cast<std::size_t>(c)]);
    Wc.block(n * k, 0, n, viscous) = Wv.middleRows(n * k, n);
    for (int i = 0; i < n; ++i) {
      Wc.block(n * k, viscous + i, n, 1) = Y.col(12 * n + i) + Y.col(13 * n + i);
      Wc(n * k + i, viscous + n + i) = 1.0;
    }
  }
  auto cond = [](Eigen::MatrixXd W) {
    for (Eigen::Index c = 0; c < W.cols(); ++c) W.col(c).normalize();
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
    return sv(0) / sv(sv.size() - 1);
  };
  const double kv = cond(Wv), kc = cond(Wc);
  EXPECT_NEAR(excitation_criterion(robot, base, x, grid, ExcitationCriterion::kCond, FrictionFit::kViscous), kv, 1e-6 * kv);
  EXPECT_NEAR(excitation_criterion(robot, base, x, grid, ExcitationCriterion::kCond, FrictionFit::kCoulomb), kc, 1e-6 * kc);
  EXPECT_GT(std::abs(kv - kc), 0.01 * kv);  // the choices are not the same numbers

  ExcitationDesignSettings s = panda_settings();
  s.max_evaluations = 400;
  s.starts = 1;
  for (const auto& [fit, columns] : {std::pair{FrictionFit::kViscous, viscous}, std::pair{FrictionFit::kCoulomb, coulomb},
                                     std::pair{FrictionFit::kModel, base.rank}}) {
    s.friction = fit;
    const ExcitationDesign d = design_optimal_excitation(robot, s);
    EXPECT_EQ(d.parameters, columns) << choice_name(fit);
    EXPECT_NEAR(excitation_criterion(robot, base, d.excitation, grid, ExcitationCriterion::kCond, fit), d.condition_number,
                1e-9 * d.condition_number)
        << choice_name(fit);
  }
}

// Against the median of 10 random draws of the same harmonics inside the same limits (about
// the range centres): at least 5 times lower (observed with the defaults, seed 7, 10000
// evaluations: 24.30 against a median of 128.1, 5.27×; before the free centres and the
// smoothed runs 25.96, 4.94×; LN_SBPLX alone with 1500 evaluations gave 3.5×). The default
// runs are CMA-ES from 4 starts when pagmo2 is built in; without it LN_SBPLX from 4
// starts, held to 3×.
TEST(ExcitationDesign, OptimizedIsAtLeastFiveTimesBetterConditionedThanRandomDraws) {
  const ExcitationDesign& d = panda_design();
  ASSERT_EQ(d.random_condition_numbers.size(), 10u);
  EXPECT_EQ(d.starts, 4);
  const double least = panda_settings().algorithm == "pagmo_cmaes" ? 5.0 : 3.0;
  EXPECT_GE(d.median_random_condition_number / d.condition_number, least)
      << "optimized " << d.condition_number << ", median random " << d.median_random_condition_number;
  EXPECT_LT(d.condition_number, *std::min_element(d.random_condition_numbers.begin(), d.random_condition_numbers.end()));
}

// The optimizer also places each joint's centre, up to half its position allowance from the
// range's centre, and the amplitude has the rest of the allowance on either side: a short
// design (3000 evaluations, one start) at an 8 s period, where slow harmonics need wide
// swings, moves centres, and the joints whose position limit binds with the centre moved
// stay inside the allowance on 10 000 points a period (joints 4 and 7 here: share 1 at 0.09
// and 0.26 of the allowance off).
TEST(ExcitationDesign, MovedCentresKeepThePositionInsideItsAllowance) {
  const SerialChain<double> robot = panda();
  ExcitationDesignSettings s = panda_settings();
  s.period = 8.0;
  s.max_evaluations = 3000;
  s.starts = 1;
  const ExcitationDesign d = design_optimal_excitation(robot, s);
  const FourierExcitationCoefficients& x = d.excitation;
  const auto& lim = robot.joint_limits();
  Eigen::VectorXd worst = Eigen::VectorXd::Zero(7), q, qd, qdd;
  auto half = [&](int i) { return 0.5 * (lim.upper[i] - lim.lower[i]) * 0.7; };
  auto mid = [&](int i) { return 0.5 * (lim.upper[i] + lim.lower[i]); };
  for (int k = 0; k < 10000; ++k) {
    x.evaluate(x.period * k / 10000.0, q, qd, qdd);
    for (int i = 0; i < 7; ++i) worst(i) = std::max(worst(i), std::abs(q(i) - mid(i)) / half(i));
  }
  int moved = 0, bound_and_moved = 0;
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(worst(i), 1.0) << "joint " << i + 1;
    EXPECT_NEAR(d.position_share(i), worst(i), 0.01) << "joint " << i + 1;
    const double shift = std::abs(x.centre(i) - mid(i)) / half(i);
    EXPECT_LE(shift, 0.5 + 1e-12) << "joint " << i + 1;
    moved += shift > 0.05;
    bound_and_moved += shift > 0.05 && d.position_share(i) > 0.99;
  }
  EXPECT_GE(moved, 3);
  EXPECT_GE(bound_and_moved, 1);
}

TEST(ExcitationDesign, FileRoundTripsAndOtherJointsAreAnError) {
  const SerialChain<double> robot = panda();
  const FourierExcitationCoefficients& x = panda_design().excitation;
  const std::string path = ::testing::TempDir() + "/panda_excitation.yaml";
  write_excitation_file(path, x, robot.joint_names(), "test");
  const FourierExcitationCoefficients y = load_excitation_file(path, robot.joint_names());
  EXPECT_EQ(y.period, x.period);
  EXPECT_EQ(y.centre, x.centre);
  EXPECT_EQ(y.sine, x.sine);  // 17 significant digits: exact
  EXPECT_EQ(y.cosine, x.cosine);
  std::vector<std::string> other = robot.joint_names();
  other[2] = "elbow";
  try {
    load_excitation_file(path, other);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: joints[2]"), std::string::npos) << e.what();
  }
  ExcitationDesignSettings one = panda_settings();
  one.harmonics = 1;
  EXPECT_THROW(design_optimal_excitation(robot, one), Error);
}

// A design used with the robot it was made for passes the limit check; its position pushed
// past a limit (the centre moved beyond the upper one), its velocity beyond the velocity
// limit (the amplitudes three times larger, with the centre kept) are Errors naming the
// source, the joint, the quantity and the limit.
TEST(ExcitationDesign, ADesignOutsideTheRobotsLimitsIsAnError) {
  const SerialChain<double> robot = panda();
  const FourierExcitationCoefficients& x = panda_design().excitation;
  EXPECT_NO_THROW(check_excitation_inside_limits(robot, x, "design"));
  auto message = [&](const FourierExcitationCoefficients& y) {
    try {
      check_excitation_inside_limits(robot, y, "edited.yaml (identification.excitation_file of p.yaml)");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FourierExcitationCoefficients moved = x;
  moved.centre(3) = robot.joint_limits().upper[3] + 0.01;
  const std::string past = message(moved);
  EXPECT_NE(past.find("edited.yaml (identification.excitation_file of p.yaml): joint '" + robot.joint_names()[3] +
                      "' reaches q = "),
            std::string::npos)
      << past;
  EXPECT_NE(past.find("beyond its limits ["), std::string::npos) << past;
  FourierExcitationCoefficients fast = x;
  fast.sine *= 3.0;
  fast.cosine *= 3.0;
  const std::string quick = message(fast);
  EXPECT_TRUE(quick.find("reaches |qd| = ") != std::string::npos || quick.find("reaches q = ") != std::string::npos)
      << quick;
  EXPECT_NE(quick.find("Design one for this problem with robotune excite"), std::string::npos) << quick;
}

}  // namespace
}  // namespace robotune
