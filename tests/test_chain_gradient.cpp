// The exact gradient of a robot file's tuning cost (issue 13 item 6): ceres::Jet through
// every closed loop (ChainTuningCost), against central differences of the cost itself, on
// the mean over one plant and on the worst case over a generated scenario set.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune {
namespace {

const std::string kProblems = std::string(ROBOTUNE_SOURCE_DIR) + "/problems/";

// Central differences of J at x, step h in the optimizer's coordinates (log10 of the gains).
Eigen::VectorXd central_differences(const ChainTuningCost& cost, const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Eigen::VectorXd plus = x, minus = x;
    plus(j) += h;
    minus(j) -= h;
    g(j) = (cost.evaluate(plus) - cost.evaluate(minus)) / (2.0 * h);
  }
  return g;
}

// The gradient at x against central differences: every component within `relative` of the
// gradient's largest component.
void expect_exact_gradient(const ChainTuningCost& cost, const Eigen::VectorXd& x, double relative) {
  Eigen::VectorXd g;
  const double value = cost.evaluate(x, &g);
  ASSERT_EQ(g.size(), x.size());
  // The Jet run computes the same value as the double one (its real part is the same arithmetic).
  EXPECT_NEAR(value, cost.evaluate(x), 1e-12 * value);
  const Eigen::VectorXd fd = central_differences(cost, x, 1e-5);
  const double scale = g.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0);
  for (Eigen::Index j = 0; j < x.size(); ++j)
    EXPECT_NEAR(g(j), fd(j), relative * scale) << cost.names()[static_cast<std::size_t>(j)] << " at x = " << x.transpose();
}

TEST(ChainTuningGradient, MatchesCentralDifferencesOnTheUr5) {
  const auto cost = make_chain_tuning_cost(load_problem(kProblems + "ur5_pick_place.yaml"));
  // The robust controller's default free gains: kp_shared, kd_shared, rho, eps.
  ASSERT_EQ(cost->names(), (std::vector<std::string>{"kp_shared", "kd_shared", "rho", "eps"}));
  EXPECT_EQ(cost->scenarios(), 1);
  EXPECT_DOUBLE_EQ(cost->evaluate(cost->start()), cost->baseline_cost());
  expect_exact_gradient(*cost, cost->start(), 1e-4);
  // Away from the start: a point inside the box where the boundary layer is active.
  Eigen::VectorXd x = cost->start();
  x(0) += 0.4;  // K_P × 2.5
  x(1) += 0.2;  // K_D × 1.6
  x(3) -= 0.5;  // ε / 3.2
  expect_exact_gradient(*cost, x.cwiseMax(cost->lower()).cwiseMin(cost->upper()), 1e-4);
}

TEST(ChainTuningGradient, TakesPerJointGainsInPassesOfFour) {
  // K_P and K_D per joint and ρ: 13 coordinates, four passes of four directions.
  Problem p = load_problem(kProblems + "ur5_pick_place.yaml");
  p.tuning.free = {{"kp", 10.0, 5000.0, true}, {"kd", 1.0, 500.0, true}, {"rho", 1.0, 1000.0, true}};
  const auto cost = make_chain_tuning_cost(p);
  ASSERT_EQ(cost->names().size(), 13u);
  EXPECT_EQ(cost->names()[5], "kp6");
  Eigen::VectorXd x = cost->start();
  for (Eigen::Index j = 0; j < 6; ++j) x(j) += 0.05 * static_cast<double>(j);  // joints' K_P apart
  expect_exact_gradient(*cost, x, 1e-4);
}

TEST(ChainTuningGradient, TakesAFifthGainInASecondPass) {
  // The default four and p_scale on a linear scale: five coordinates, two passes of four
  // directions (the second with one lane seeded).
  Problem p = load_problem(kProblems + "ur5_pick_place.yaml");
  p.tuning.free = {{"kp_shared", 10.0, 5000.0, true}, {"kd_shared", 1.0, 500.0, true}, {"rho", 1.0, 1000.0, true},
                   {"eps", 1e-3, 1.0, true},           {"p_scale", 0.2, 5.0, false}};
  const auto cost = make_chain_tuning_cost(p);
  ASSERT_EQ(cost->names().size(), 5u);
  Eigen::VectorXd x = cost->start();
  x(3) -= 0.5;  // ε / 3.2: the p_scale of P moves the robust term's direction
  expect_exact_gradient(*cost, x, 1e-4);
}

TEST(ChainTuningGradient, IsTheWorstScenariosOnAGeneratedSet) {
  // The ceiling-mounted UR5: 8 sampled payloads, the worst-case aggregate.
  const auto cost = make_chain_tuning_cost(load_problem(kProblems + "ur5_ceiling.yaml"));
  EXPECT_EQ(cost->scenarios(), 8);
  expect_exact_gradient(*cost, cost->start(), 1e-4);
}

TEST(ChainTuningGradient, TakesTheSpacesSizeAndNeedsARobotFile) {
  const auto cost = make_chain_tuning_cost(load_problem(kProblems + "ur5_pick_place.yaml"));
  EXPECT_THROW(cost->evaluate(Eigen::VectorXd::Zero(3)), Error);
  EXPECT_THROW(make_chain_tuning_cost(load_problem(kProblems + "scara_seed.yaml")), Error);
}

}  // namespace
}  // namespace robotune
