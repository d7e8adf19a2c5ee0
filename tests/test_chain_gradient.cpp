// The exact gradient of a robot file's tuning cost (issue 13 item 6): ceres::Jet through
// every closed loop (ChainTuningCost), against central differences of the cost itself, on
// the mean over one plant and on the worst case over a generated scenario set; and the
// cost and gradient from scenario terms computed anywhere, in any grouping (issue 16
// item 5), bit-identical to one process's loop.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"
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

// The baseline's scenarios go through the distributor the cost is made with (an empty point:
// the controller section's gains), and costs made without a baseline (terms only, as the
// other ranks of mpirun make them; their terms leave the failure penalty to the reduction)
// serve every evaluation: the baseline cost, each cost and gradient, a batch's costs and a
// failed scenario's penalty are those of one process, bit for bit. "Rank 0" computes the
// even pairs, the terms-only cost the odd ones.
TEST(ChainScenarioTerms, TheBaselineIsSpreadAndTermsOnlyCostsServeEveryEvaluation) {
  set_evaluation_threads(1);
  Problem p = load_problem(kProblems + "ur5_ceiling.yaml");
  p.simulation.duration = 0.6;
  p.tuning.scenarios.resize(4);
  for (std::size_t s = 0; s < p.tuning.scenarios.size(); ++s) {
    p.tuning.scenarios[s].payload = 0.5 * static_cast<double>(s);
    p.tuning.scenarios[s].noise_seed = 1 + static_cast<unsigned>(s);
  }
  // A runaway is a state norm above 2.5: the baseline's loops stay below it (observed: above
  // 2.0 at 0.44 s), while at the box's smallest gains the two heaviest payloads sag beyond.
  p.simulation.divergence_threshold = 2.5;
  const auto one = make_chain_tuning_cost(p);
  ChainTuningCostOptions terms_only;
  terms_only.baseline = false;
  const auto other = make_chain_tuning_cost(p, terms_only);
  EXPECT_EQ(other->baseline_cost(), 0.0);
  std::vector<int> seen;  // each call's pair count, negative for the baseline
  ChainTuningCostOptions spread_options;
  spread_options.distributor = [&](const Eigen::VectorXd& x, bool gradient, int count, const ScenarioRunner& here) {
    seen.push_back(x.size() == 0 ? -count : count);
    std::vector<int> even, odd;
    for (int i = 0; i < count; ++i) (i % 2 ? odd : even).push_back(i);
    const std::vector<ScenarioTerm> mine = here(even);
    const std::vector<ScenarioTerm> theirs =
        x.size() == 0 ? other->scenario_terms(x, odd, gradient)
                      : batch_scenario_terms(x, static_cast<int>(other->start().size()), other->scenarios(), odd,
                                             [&](const Eigen::VectorXd& at, const std::vector<int>& indices) {
                                               return other->scenario_terms(at, indices, gradient);
                                             });
    std::vector<ScenarioTerm> all(static_cast<std::size_t>(count));
    for (std::size_t k = 0; k < even.size(); ++k) all[static_cast<std::size_t>(even[k])] = mine[k];
    for (std::size_t k = 0; k < odd.size(); ++k) all[static_cast<std::size_t>(odd[k])] = theirs[k];
    return all;
  };
  const auto spread = make_chain_tuning_cost(p, spread_options);
  EXPECT_TRUE(same_bits(spread->baseline_cost(), one->baseline_cost()))
      << spread->baseline_cost() << " vs " << one->baseline_cost();
  EXPECT_EQ(seen, std::vector<int>{-4});
  Eigen::VectorXd x = one->start();
  x(0) += 0.3;
  x(3) -= 0.4;
  const Eigen::VectorXd low = one->lower();
  for (const Eigen::VectorXd& at : {x, low}) {
    Eigen::VectorXd g_one, g_spread;
    EXPECT_TRUE(same_bits(spread->evaluate(at, &g_spread), one->evaluate(at, &g_one)));
    EXPECT_TRUE(g_spread == g_one);
    EXPECT_TRUE(same_bits(spread->evaluate(at), one->evaluate(at)));
  }
  const std::vector<double> batch = spread->evaluate_batch({x, low, one->start()});
  ASSERT_EQ(batch.size(), 3u);
  EXPECT_TRUE(same_bits(batch[0], one->evaluate(x)));
  EXPECT_TRUE(same_bits(batch[1], one->evaluate(low)));
  EXPECT_TRUE(same_bits(batch[2], one->evaluate(one->start())));
  EXPECT_EQ(seen, (std::vector<int>{-4, 4, 4, 4, 4, 12}));
  // At the smallest gains the heaviest payload's loop fails: its term is what it ran,
  // flagged (scenario 3, odd: computed by the terms-only cost), and the cost carries the
  // failure penalty (100 times the baseline's cost) that the reduction adds.
  const std::vector<ScenarioTerm> failing = other->scenario_terms(low, {3}, false);
  ASSERT_TRUE(failing[0].failed) << "the heaviest payload's loop no longer fails at the smallest gains";
  EXPECT_LT(failing[0].cost, 100.0 * one->baseline_cost());
  EXPECT_GT(one->evaluate(low), 100.0 * one->baseline_cost() / 4);
  EXPECT_THROW(other->scenario_terms(Eigen::VectorXd(), {0}, true), Error);  // the baseline: no gradient
  set_evaluation_threads(0);
}

// A batch of points (a pso_gen generation) gives each point's evaluate(x) bit for bit, through
// "ranks" that see every (point, scenario) pair at once, on threads, and without a
// distributor; on a set of 3 scenarios and on a single scenario (where only the batch has
// anything to spread).
TEST(ChainScenarioTerms, ABatchOfPointsGivesEachPointsCostBitForBit) {
  set_evaluation_threads(1);
  const std::vector<std::pair<std::size_t, ScenarioAggregate>> cases{
      {3, ScenarioAggregate::kMean}, {3, ScenarioAggregate::kWorst}, {0, ScenarioAggregate::kMean}};
  for (const auto& [scenarios, aggregate] : cases) {
    Problem p = load_problem(kProblems + "ur5_ceiling.yaml");
    p.simulation.duration = 0.5;
    p.tuning.aggregate = aggregate;  // the mean sees the terms' order, the worst their choice
    p.tuning.scenarios.resize(scenarios);
    for (std::size_t s = 0; s < scenarios; ++s) {
      p.tuning.scenarios[s].payload = 0.8 * static_cast<double>(s);
      p.tuning.scenarios[s].noise_seed = 3 + static_cast<unsigned>(s);
    }
    const auto cost = make_chain_tuning_cost(p);
    const int count = cost->scenarios();
    ASSERT_EQ(count, scenarios ? 3 : 1);
    std::vector<Eigen::VectorXd> points;
    for (int b = 0; b < 4; ++b) {
      Eigen::VectorXd x = cost->start();
      x(0) += 0.15 * b;
      x(x.size() - 1) -= 0.1 * b;
      points.push_back(x);
    }
    std::vector<double> one_by_one;
    for (const Eigen::VectorXd& x : points) one_by_one.push_back(cost->evaluate(x));
    const auto same = [&](const std::vector<double>& batch, const std::string& how) {
      ASSERT_EQ(batch.size(), points.size()) << how;
      for (std::size_t b = 0; b < points.size(); ++b)
        EXPECT_TRUE(same_bits(batch[b], one_by_one[b])) << how << ", point " << b << ": " << batch[b] << " vs "
                                                        << one_by_one[b];
    };
    same(cost->evaluate_batch(points), "no distributor");
    for (const int k : {2, 3, 5}) {
      int calls = 0;
      int pairs = 0;
      cost->set_scenario_distributor([&](const Eigen::VectorXd& x, bool g, int n, const ScenarioRunner& here) {
        pairs = n;
        EXPECT_EQ(x.size(), static_cast<Eigen::Index>(points.size()) * cost->start().size());  // the points, stacked
        EXPECT_FALSE(g);
        return as_ranks(k, &calls)(x, g, n, here);
      });
      same(cost->evaluate_batch(points), std::to_string(k) + " ranks");
      EXPECT_EQ(calls, 1);  // the whole batch in one distributed evaluation
      EXPECT_EQ(pairs, 4 * count);
      cost->set_scenario_distributor(scenario_threads(k));
      same(cost->evaluate_batch(points), std::to_string(k) + " threads");
      cost->set_scenario_distributor(nullptr);
    }
  }
  set_evaluation_threads(0);
  // Pairs outside the batch, and a batch that is no whole number of points.
  const auto terms = [](const Eigen::VectorXd&, const std::vector<int>& indices) {
    return std::vector<ScenarioTerm>(indices.size());
  };
  EXPECT_EQ(batch_scenario_terms(Eigen::VectorXd::Zero(6), 3, 2, {0, 1, 2, 3}, terms).size(), 4u);
  EXPECT_THROW(batch_scenario_terms(Eigen::VectorXd::Zero(6), 3, 2, {4}, terms), Error);
  EXPECT_THROW(batch_scenario_terms(Eigen::VectorXd::Zero(6), 3, 2, {-1}, terms), Error);
  EXPECT_THROW(batch_scenario_terms(Eigen::VectorXd::Zero(7), 3, 2, {0}, terms), Error);
  // Consecutive pairs of one point reach its runner together, as scenario indices.
  std::vector<std::vector<int>> seen;
  const auto note = [&](const Eigen::VectorXd&, const std::vector<int>& i) {
    seen.push_back(i);
    return std::vector<ScenarioTerm>(i.size());
  };
  batch_scenario_terms(Eigen::VectorXd::Zero(6), 3, 2, {0, 1, 3, 2}, note);
  EXPECT_EQ(seen, (std::vector<std::vector<int>>{{0, 1}, {1, 0}}));
  seen.clear();
  batch_scenario_terms(Eigen::VectorXd::Zero(6), 3, 2, {0, 2, 1}, note);
  EXPECT_EQ(seen, (std::vector<std::vector<int>>{{0}, {0}, {1}}));
}

// The tuning stage hands pagmo_pso_gen's first population and each generation to the
// scenario distributor as one batch: 20 evaluations in 4 gains are a population of 8 and one
// generation, two distributed calls of 8 (point, scenario) pairs (one scenario), not 16 of one;
// before them the baseline's one scenario (an empty point).
TEST(ChainScenarioTerms, TheTuningStageSendsPsoGenGenerationsAsOneBatch) {
  const std::vector<std::string> pagmo = pagmo_algorithms();
  if (std::find(pagmo.begin(), pagmo.end(), "pagmo_pso_gen") == pagmo.end()) GTEST_SKIP() << "built without pagmo2";
  Problem p = load_problem(kProblems + "ur5_ceiling.yaml");
  p.simulation.duration = 0.3;
  p.tuning.scenarios.clear();
  p.tuning.optimizer = "pagmo_pso_gen";
  p.tuning.max_evaluations = 20;
  std::vector<int> pairs;
  ChainPipelineIo io;
  io.last_stage = ChainStage::kTune;
  io.all_stages = false;
  io.scenario_distributor = [&](const Eigen::VectorXd& x, bool gradient, int n, const ScenarioRunner& here) {
    EXPECT_FALSE(gradient);
    if (x.size() > 0) EXPECT_EQ(x.size(), 4 * n);  // the points of 4 gains, stacked
    pairs.push_back(x.size() == 0 ? -n : n);
    return here([n] {
      std::vector<int> all(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
      return all;
    }());
  };
  const ChainPipelineSummary s = run_chain_pipeline(p, io);
  EXPECT_EQ(s.tune_scenarios, 1);
  EXPECT_EQ(s.tune_history.size(), 16u);
  EXPECT_EQ(pairs, (std::vector<int>{-1, 8, 8}));
}

TEST(ChainScenarioTerms, AnIndexOutsideTheSetIsAnError) {
  const auto cost = make_chain_tuning_cost(load_problem(kProblems + "ur5_ceiling.yaml"));
  EXPECT_THROW(cost->scenario_terms(cost->start(), {8}, false), Error);
  EXPECT_THROW(cost->scenario_terms(cost->start(), {-1}, false), Error);
  EXPECT_EQ(cost->scenario_terms(cost->start(), {}, true).size(), 0u);
}

}  // namespace
}  // namespace robotune
