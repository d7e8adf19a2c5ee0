// The SCARA's tuning objective split into scenario terms (issue 16 item 5): terms computed by
// other objectives of the same problem, as the ranks of mpirun compute them (made with
// TuningObjective::terms_only: no baseline, no failure cost of their own), give the cost and
// gradient of one process bit for bit; a batch of points equals the points one by one; a
// stop anywhere ends the evaluation, a malformed term is an error; pso_gen's generations
// reach the distributor as one batch.

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/optimizer.hpp"

namespace robotune {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_TRUE(same_bits(a.data()[i], b.data()[i])) << what << " [" << i << "]: " << a.data()[i] << " vs "
                                                     << b.data()[i];
}

void expect_same(const TuningEvaluationResult& a, const TuningEvaluationResult& b, const std::string& what) {
  EXPECT_TRUE(same_bits(a.cost, b.cost)) << what << ": " << a.cost << " vs " << b.cost;
  EXPECT_TRUE(same_bits(a.value, b.value)) << what;
  ASSERT_EQ(a.scenario_costs.size(), b.scenario_costs.size()) << what;
  for (std::size_t s = 0; s < a.scenario_costs.size(); ++s)
    EXPECT_TRUE(same_bits(a.scenario_costs[s], b.scenario_costs[s])) << what << " scenario " << s;
  expect_same_bits(a.gradient, b.gradient, what + " gradient");
  expect_same_bits(a.peak_command_ratio, b.peak_command_ratio, what + " peak ratio");
  expect_same_bits(a.peak_command_gradient, b.peak_command_gradient, what + " peak gradient");
  EXPECT_EQ(a.failed, b.failed) << what;
  EXPECT_EQ(a.note, b.note) << what;
}

// The seed over 1 s with five scenarios; with `failing`, the last one a plant 50 times lighter
// than the model whose unsaturated loop diverges (a failed term: the reduction adds the
// failure cost), else a plain one.
Problem five_scenarios(ScenarioAggregate aggregate, GradientMethod gradient, bool failing = true) {
  Problem p = seed_problem();
  p.simulation.duration = 1.0;
  p.simulation.saturate = false;
  p.tuning.scenarios = {{5.0, 1.0, 1}, {2.0, 1.0, 2}, {0.0, 1.1, 3}, {4.0, 0.9, 4}, {0.1, 0.02, 5}};
  if (!failing) p.tuning.scenarios.back() = {1.0, 1.0, 5};
  p.tuning.aggregate = aggregate;
  p.tuning.gradient = gradient;
  return p;
}

// K "ranks": rank r computes the pairs r, r + K, …; rank 0 with the runner it is given (the
// objective under test), the others with their own terms-only objectives, taken last first.
// Each call's pair count is kept, negative for the baseline (an empty point).
ScenarioDistributor as_ranks(const std::vector<std::unique_ptr<TuningObjective>>& others, std::vector<int>* pairs) {
  return [&others, pairs](const Eigen::VectorXd& points, bool gradient, int count, const ScenarioRunner& here) {
    const int k = static_cast<int>(others.size()) + 1;
    std::vector<ScenarioTerm> all(static_cast<std::size_t>(count));
    for (int r = k - 1; r >= 0; --r) {
      std::vector<int> mine;
      for (int i = r; i < count; i += k) mine.push_back(i);
      if (mine.empty()) continue;
      const TuningObjective* other = r > 0 ? others[static_cast<std::size_t>(r - 1)].get() : nullptr;
      std::vector<ScenarioTerm> terms;
      if (!other)
        terms = here(mine);
      else if (points.size() == 0)
        terms = other->scenario_terms(points, mine, gradient);
      else
        terms = batch_scenario_terms(points, other->space().size(), other->scenario_count(), mine,
                                     [&](const Eigen::VectorXd& x, const std::vector<int>& indices) {
                                       return other->scenario_terms(x, indices, gradient);
                                     });
      for (std::size_t m = 0; m < mine.size(); ++m) all[static_cast<std::size_t>(mine[m])] = terms[m];
    }
    pairs->push_back(points.size() == 0 ? -count : count);
    return all;
  };
}

TEST(TuningObjectiveRanks, TermsFromOtherObjectivesGiveTheCostOfOneProcessBitForBit) {
  for (const bool failing : {true, false})
  for (const ScenarioAggregate aggregate : {ScenarioAggregate::kMean, ScenarioAggregate::kWorst})
    for (const GradientMethod method : {GradientMethod::kExact, GradientMethod::kFiniteDifference}) {
      const Problem p = five_scenarios(aggregate, method, failing);
      const std::string how = std::string(aggregate == ScenarioAggregate::kMean ? "mean" : "worst") +
                              (method == GradientMethod::kExact ? ", exact" : ", finite differences") +
                              (failing ? ", one failing" : "");
      TuningObjective serial(p);
      serial.set_threads(1);
      const Eigen::VectorXd x = serial.space().to_x(serial.space().baseline()).array() + 0.05;
      const TuningEvaluationResult value = serial.evaluate(x);
      const TuningEvaluationResult slope = serial.evaluate_with_gradient(x);
      ASSERT_EQ(value.failed, failing ? 1 : 0) << how;  // the light plant's term is a failure
      ASSERT_EQ(slope.gradient.size(), serial.space().size());
      // Without the failure the worst case is a scenario's own slope (with it, the failed
      // term's zero).
      if (!failing) EXPECT_GT(slope.gradient.norm(), 0.0) << how;
      for (const int k : {1, 2, 3, 6}) {
        std::vector<std::unique_ptr<TuningObjective>> others;
        for (int r = 1; r < k; ++r) others.push_back(TuningObjective::terms_only(p));
        std::vector<int> pairs;
        // The baseline's scenarios go through the distributor too: the same baseline cost and
        // failure penalty (the terms-only objectives have neither).
        TuningObjective spread(p, as_ranks(others, &pairs));
        const std::string at = how + ", K = " + std::to_string(k);
        EXPECT_TRUE(same_bits(spread.baseline_cost(), serial.baseline_cost())) << at;
        expect_same(spread.evaluate(x), value, at);
        expect_same(spread.evaluate_with_gradient(x), slope, at + " with the gradient");
        // Central differences send x and the 2n points around it as one batch.
        const int n = serial.space().size();
        EXPECT_EQ(pairs, (std::vector<int>{-5, 5, method == GradientMethod::kExact ? 5 : (2 * n + 1) * 5})) << at;
        EXPECT_EQ(spread.simulations(), 2) << at;
      }
    }
}

TEST(TuningObjectiveRanks, ABatchIsThePointsOneByOneAndIsRecordedInOrder) {
  const Problem p = five_scenarios(ScenarioAggregate::kMean, GradientMethod::kExact);
  TuningObjective serial(p);
  const Eigen::VectorXd x0 = serial.space().to_x(serial.space().baseline());
  std::vector<Eigen::VectorXd> points;
  for (int k = 0; k < 4; ++k) points.push_back(x0.array() + 0.03 * k);
  std::vector<TuningEvaluationResult> one_by_one;
  for (const Eigen::VectorXd& x : points) one_by_one.push_back(serial.evaluate(x));
  std::vector<std::unique_ptr<TuningObjective>> others;
  for (int r = 1; r < 3; ++r) others.push_back(TuningObjective::terms_only(p));
  std::vector<int> pairs;
  TuningObjective spread(p, as_ranks(others, &pairs));
  for (int threads : {0, 1, 3}) {  // 0: through the three "ranks"; else on threads here
    if (threads > 0) {
      spread.set_scenario_distributor(nullptr);
      spread.set_threads(threads);
    }
    spread.reset();
    const std::vector<TuningEvaluationResult> batch = spread.evaluate_batch(points);
    ASSERT_EQ(batch.size(), points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      expect_same(batch[k], one_by_one[k], "point " + std::to_string(k) + ", threads " + std::to_string(threads));
    ASSERT_EQ(spread.history().size(), points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      EXPECT_EQ(spread.history()[k].x, points[k]);
      EXPECT_EQ(spread.history()[k].cost, serial.history()[k].cost);
      EXPECT_EQ(spread.history()[k].best_cost, serial.history()[k].best_cost);
    }
    EXPECT_EQ(spread.best_x(), serial.best_x());
  }
  EXPECT_EQ(pairs, (std::vector<int>{-5, 4 * 5}));  // the baseline, then one call for the whole batch
  EXPECT_TRUE(spread.evaluate_batch({}).empty());
  EXPECT_THROW(spread.evaluate_batch({x0, Eigen::VectorXd::Zero(x0.size() + 1)}), Error);
}

TEST(TuningObjectiveRanks, AStopAnywhereEndsTheEvaluationAndMalformedTermsAreErrors) {
  const Problem p = five_scenarios(ScenarioAggregate::kMean, GradientMethod::kExact);
  TuningObjective objective(p);
  const Eigen::VectorXd x = objective.space().to_x(objective.space().baseline());
  // Another rank was stopped (its share says so): the evaluation ends as TuningStopped,
  // nothing recorded.
  objective.set_scenario_distributor([](const Eigen::VectorXd&, bool, int, const ScenarioRunner&) -> std::vector<ScenarioTerm> {
    throw Interrupted("rank 1: interrupted");
  });
  EXPECT_THROW(objective.evaluate(x), TuningStopped);
  EXPECT_THROW(objective.evaluate_with_gradient(x), TuningStopped);
  EXPECT_EQ(objective.simulations(), 0);
  // A term without its four peak commands, or too few terms, or a gradient of the wrong size.
  const auto returning = [&](std::function<void(std::vector<ScenarioTerm>&)> spoil) {
    return [&objective, spoil](const Eigen::VectorXd& points, bool gradient, int count, const ScenarioRunner& here) {
      (void)points;
      (void)gradient;
      std::vector<int> all;
      for (int i = 0; i < count; ++i) all.push_back(i);
      std::vector<ScenarioTerm> terms = here(all);
      spoil(terms);
      return terms;
    };
  };
  objective.set_scenario_distributor(returning([](std::vector<ScenarioTerm>& t) { t[2].extras.resize(3); }));
  EXPECT_THROW(objective.evaluate(x), Error);
  objective.set_scenario_distributor(returning([](std::vector<ScenarioTerm>& t) { t.pop_back(); }));
  EXPECT_THROW(objective.evaluate(x), Error);
  objective.set_scenario_distributor(returning([](std::vector<ScenarioTerm>& t) { t[0].gradient.resize(1); }));
  EXPECT_THROW(objective.evaluate_with_gradient(x), Error);
  objective.set_scenario_distributor(nullptr);
  EXPECT_THROW(objective.scenario_terms(x, {5}, false), Error);   // five scenarios: 0 to 4
  EXPECT_THROW(objective.scenario_terms(x, {-1}, false), Error);
  EXPECT_THROW(objective.scenario_terms(x.head(1), {0}, false), Error);
  EXPECT_THROW(objective.scenario_terms(Eigen::VectorXd(), {0}, true), Error);  // the baseline: no gradient
  // The baseline's terms (an empty point) are those of its gains.
  const std::vector<ScenarioTerm> base = objective.scenario_terms(Eigen::VectorXd(), {0, 4}, false);
  ASSERT_EQ(base.size(), 2u);
  EXPECT_FALSE(base[0].failed);
  EXPECT_TRUE(base[1].failed);  // the light plant diverges
  const TuningEvaluationResult at_gains = objective.evaluate_gains(objective.space().baseline());
  ASSERT_LE(at_gains.peak_command_ratio.maxCoeff(), 1.0);  // no peak-command penalty in its scenario costs
  EXPECT_TRUE(same_bits(base[0].cost, at_gains.scenario_costs[0]));
  // A stop requested here: the terms are not computed to the end, the evaluation stops.
  request_stop();
  EXPECT_THROW(objective.scenario_terms(x, {0}, false), Interrupted);
  EXPECT_THROW(objective.evaluate(x), TuningStopped);
  clear_stop();
  EXPECT_NO_THROW(objective.evaluate(x));
}

// pso_gen hands its first population and each generation to the objective's batch: on the
// single-scenario seed, 20 evaluations are three calls of the distributor with 6 pairs each
// (a population of 6 for two gains, pagmo_population_size: the first population and two
// generations), and the tuning is that of one process (that a batch gives the candidates of
// one point at a time: PopulationMethod.HandsPsoGensGenerationsToTheBatchObjective).
TEST(TuningObjectiveRanks, PsoGenGenerationsReachTheDistributorAsOneBatch) {
  if (!ROBOTUNE_WITH_PAGMO) GTEST_SKIP() << "built without pagmo2";
  Problem p = seed_problem();
  p.simulation.duration = 1.0;
  p.tuning.free = {{"kp_shared", 10, 5000, true}, {"kd_shared", 1, 500, true}};
  TuningSettings s;
  s.max_evaluations = 20;
  TuningObjective serial(p);
  const TuningResult one = make_optimizer("pagmo_pso_gen")->minimize(serial, s);
  std::vector<std::unique_ptr<TuningObjective>> others;
  others.push_back(TuningObjective::terms_only(p));
  std::vector<int> pairs;
  TuningObjective spread(p, as_ranks(others, &pairs));
  const TuningResult two = make_optimizer("pagmo_pso_gen")->minimize(spread, s);
  EXPECT_EQ(pairs, (std::vector<int>{-1, 6, 6, 6}));
  EXPECT_EQ(two.simulations, one.simulations);
  EXPECT_TRUE(same_bits(two.best_cost, one.best_cost));
  ASSERT_EQ(two.history.size(), one.history.size());
  for (std::size_t k = 0; k < one.history.size(); ++k) {
    EXPECT_EQ(two.history[k].x, one.history[k].x) << k;
    EXPECT_TRUE(same_bits(two.history[k].cost, one.history[k].cost)) << k;
  }
}

// The peak-command ratios' exact derivatives (Ipopt's constraint Jacobian), reduced from the
// terms' extras, against central differences of the ratios themselves.
TEST(TuningObjectiveRanks, ThePeakCommandGradientMatchesFiniteDifferences) {
  Problem p = seed_problem();
  p.simulation.duration = 1.0;
  p.tuning.scenarios = {{5.0, 1.0, 1}, {2.0, 1.0, 2}};
  TuningObjective objective(p);
  const GainSpace& space = objective.space();
  const Eigen::VectorXd x = space.to_x(space.baseline()).array() + 0.05;
  const TuningEvaluationResult r = objective.evaluate_with_gradient(x);
  ASSERT_EQ(r.peak_command_gradient.cols(), space.size());
  EXPECT_GT(r.peak_command_gradient.norm(), 0.0);
  for (int j = 0; j < space.size(); ++j) {
    const double h = 1e-6;
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const Eigen::Vector4d fd =
        (objective.evaluate(xp).peak_command_ratio - objective.evaluate(xm).peak_command_ratio) / (2 * h);
    for (int i = 0; i < 4; ++i)
      // The ratio is the largest |u_i| over the run, smooth where the largest sample stays the
      // same: 1e-4 relative plus 1e-6 of the ratio bounds truncation and round-off.
      EXPECT_NEAR(r.peak_command_gradient(i, j), fd(i), 1e-4 * std::abs(fd(i)) + 1e-6 * r.peak_command_ratio(i))
          << space.parameters()[static_cast<std::size_t>(j)].name << ", joint " << i + 1;
  }
}

// The split objective keeps the numbers of the loop it replaced: `robotune tune --evaluate
// --json` at fb0f0b8 (before the split; its objective ran every scenario in one loop and
// added the failure penalty inside it) printed these costs and gradients at the baseline for
// the five scenarios above, written as a problem file, with the mean (one failing scenario:
// the cost is the penalty's) and for problems/tune_robust_payloads_worst.yaml (three payloads,
// the worst). Relative 1e-12: the same arithmetic to the last bits on this CPU, with room for
// another libm.
TEST(TuningObjectiveRanks, TheSplitKeepsTheNumbersOfTheLoopItReplaced) {
  const std::string dir = ::testing::TempDir() + "robotune_tuning_ranks/";
  std::filesystem::create_directories(dir);
  const std::string source = ROBOTUNE_SOURCE_DIR;
  {
    std::ofstream f(dir + "five.yaml");
    f << "extends: " << source << "/problems/scara_seed.yaml\n"
      << "simulation: {duration: 1.0, saturate: false}\n"
      << "tuning:\n  aggregate: mean\n  scenarios:\n"
      << "    - {payload: 5.0, mass_scale: 1.0, noise_seed: 1}\n    - {payload: 2.0, mass_scale: 1.0, noise_seed: 2}\n"
      << "    - {payload: 0.0, mass_scale: 1.1, noise_seed: 3}\n    - {payload: 4.0, mass_scale: 0.9, noise_seed: 4}\n"
      << "    - {payload: 0.1, mass_scale: 0.02, noise_seed: 5}\n";
  }
  struct Golden {
    std::string file;
    double cost;
    std::vector<double> gradient;
  };
  const std::vector<Golden> golden = {
      {dir + "five.yaml", 13522.757481546045,
       {6.674706652496323e-06, 2.8773035068984413e-06, -4.977356750033267e-05, 4.834895884972969e-06,
        -3.444812216043824e-06, -1.4492846261403197e-06, 8.284190559954649e-06, -2.3550605771811305e-06,
        -5.417720724815503e-06, 5.417720724815503e-06}},
      {source + "/problems/tune_robust_payloads_worst.yaml", 0.0002837351534786486,
       {7.248009281501205e-06, -6.65880277967648e-06, -0.0007454899733744195, 5.128814260861562e-06,
        -3.841777222496055e-06, -1.282281903160412e-06, 2.0857385424987628e-05, -2.4820543838645404e-06,
        -8.712347704270621e-05, 8.712347704270621e-05}}};
  for (const Golden& g : golden) {
    TuningObjective objective(load_problem(g.file));
    const GainSpace& space = objective.space();
    const TuningEvaluationResult r = objective.evaluate_with_gradient(space.to_x(space.baseline()));
    EXPECT_NEAR(r.cost, g.cost, 1e-12 * g.cost) << g.file;
    ASSERT_EQ(r.gradient.size(), static_cast<Eigen::Index>(g.gradient.size())) << g.file;
    for (std::size_t j = 0; j < g.gradient.size(); ++j)
      EXPECT_NEAR(r.gradient(static_cast<Eigen::Index>(j)), g.gradient[j], 1e-12 * std::abs(g.gradient[j]) + 1e-300)
          << g.file << ", " << space.parameters()[j].name;
  }
}

}  // namespace
}  // namespace robotune
