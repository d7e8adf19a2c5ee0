// The exact gradient of a robot file's tuning cost (issue 13 item 6): ceres::Jet through
// every closed loop (ChainTuningCost), against central differences of the cost itself, on
// the mean over one plant and on the worst case over a generated scenario set; and the
// cost and gradient from scenario terms computed anywhere, in any grouping (issue 16
// item 5), bit-identical to one process's loop.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/evaluation_threads.hpp"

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

// A distributor as K ranks would be: rank r computes the scenarios r, r + K, … (each rank's
// share in one call of the runner, the ranks taken last first), and the terms are put back
// in scenario order.
ScenarioDistributor as_ranks(int k, int* calls) {
  return [k, calls](const Eigen::VectorXd&, bool, int scenarios, const ScenarioRunner& here) {
    std::vector<ScenarioTerm> all(static_cast<std::size_t>(scenarios));
    for (int r = k - 1; r >= 0; --r) {
      std::vector<int> mine;
      for (int i = r; i < scenarios; i += k) mine.push_back(i);
      const std::vector<ScenarioTerm> terms = here(mine);
      for (std::size_t m = 0; m < mine.size(); ++m) all[static_cast<std::size_t>(mine[m])] = terms[m];
    }
    ++*calls;
    return all;
  };
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The cost and its gradient from a distributor equal one process's loop bit for bit, for
// K = 1, 2, 3 and 5 "ranks", the mean and the worst, with and without the gradient; so does
// reducing the terms directly. The set: 6 payloads from 0 to 2.5 kg with their own noise.
TEST(ChainScenarioTerms, AnyGroupingGivesTheCostAndGradientOfOneLoopBitForBit) {
  set_evaluation_threads(1);  // without a distributor, one thread: the plain loop over the scenarios
  for (const ScenarioAggregate aggregate : {ScenarioAggregate::kMean, ScenarioAggregate::kWorst}) {
    Problem p = load_problem(kProblems + "ur5_ceiling.yaml");
    p.simulation.duration = 0.6;
    p.tuning.aggregate = aggregate;
    p.tuning.scenarios.resize(6);
    for (std::size_t s = 0; s < p.tuning.scenarios.size(); ++s) {
      p.tuning.scenarios[s].payload = 0.5 * static_cast<double>(s);
      p.tuning.scenarios[s].noise_seed = 1 + static_cast<unsigned>(s);
    }
    const auto cost = make_chain_tuning_cost(p);
    ASSERT_EQ(cost->scenarios(), 6);
    EXPECT_EQ(cost->worst_case(), aggregate == ScenarioAggregate::kWorst);
    Eigen::VectorXd x = cost->start();
    x(0) += 0.3;
    x(3) -= 0.4;
    Eigen::VectorXd g_loop;
    const double j_loop = cost->evaluate(x, &g_loop), v_loop = cost->evaluate(x);
    // The terms, reduced here: their mean (or worst) is the loop's.
    std::vector<int> all(6);
    for (int i = 0; i < 6; ++i) all[static_cast<std::size_t>(i)] = i;
    Eigen::VectorXd g_terms;
    const std::vector<ScenarioTerm> terms = cost->scenario_terms(x, all, true);
    EXPECT_TRUE(same_bits(reduce_scenario_terms(terms, cost->worst_case(), &g_terms), j_loop));
    EXPECT_TRUE(same_bits(reduce_scenario_terms(cost->scenario_terms(x, all, false), cost->worst_case(), nullptr),
                          v_loop));
    // A term's cost is its own closed loop's, whichever group it was computed in.
    EXPECT_TRUE(same_bits(cost->scenario_terms(x, {4}, false)[0].cost, cost->scenario_terms(x, all, false)[4].cost));
    for (const int k : {1, 2, 3, 5}) {
      int calls = 0;
      cost->set_scenario_distributor(as_ranks(k, &calls));
      Eigen::VectorXd g;
      const double j = cost->evaluate(x, &g), v = cost->evaluate(x);
      EXPECT_EQ(calls, 2);
      // The same on k threads (scenario_threads; what --threads k gives a robot file's cost).
      cost->set_scenario_distributor(scenario_threads(k));
      Eigen::VectorXd g_threads;
      EXPECT_TRUE(same_bits(cost->evaluate(x, &g_threads), j_loop)) << k << " threads";
      EXPECT_TRUE(g_threads == g_loop) << k << " threads";
      EXPECT_TRUE(same_bits(j, j_loop)) << k << ": " << j << " vs " << j_loop;
      EXPECT_TRUE(same_bits(v, v_loop)) << k << ": " << v << " vs " << v_loop;
      ASSERT_EQ(g.size(), g_loop.size());
      for (Eigen::Index i = 0; i < g.size(); ++i) EXPECT_TRUE(same_bits(g(i), g_loop(i))) << k << ", " << i;
      cost->set_scenario_distributor(nullptr);
    }
    // The worst is one scenario's own cost; the mean is not any one's.
    const auto hits = std::count_if(terms.begin(), terms.end(), [&](const ScenarioTerm& t) { return t.cost == j_loop; });
    EXPECT_EQ(hits, aggregate == ScenarioAggregate::kWorst ? 1 : 0);
  }
  set_evaluation_threads(0);
  EXPECT_THROW(reduce_scenario_terms({}, false, nullptr), Error);
  Eigen::VectorXd g;  // terms whose gradients differ in size
  EXPECT_THROW(reduce_scenario_terms({ScenarioTerm{1.0, Eigen::VectorXd::Zero(3), false, ""},
                                      ScenarioTerm{2.0, Eigen::VectorXd::Zero(2), false, ""}},
                                     false, &g),
               Error);
}

TEST(ChainScenarioTerms, AnIndexOutsideTheSetIsAnError) {
  const auto cost = make_chain_tuning_cost(load_problem(kProblems + "ur5_ceiling.yaml"));
  EXPECT_THROW(cost->scenario_terms(cost->start(), {8}, false), Error);
  EXPECT_THROW(cost->scenario_terms(cost->start(), {-1}, false), Error);
  EXPECT_EQ(cost->scenario_terms(cost->start(), {}, true).size(), 0u);
}

}  // namespace
}  // namespace robotune
