// pagmo2's population methods behind the box minimizer: each finds the closed-form minimum
// of an ill-conditioned quadratic in a box, stays inside the box, starts from the given
// point, spends at most its budget in whole generations, repeats itself for a seed, and
// passes on what the objective throws.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/box_minimizer.hpp"

namespace robotune {
namespace {

// 1 + Σ w_j (x_j − c_j)²: minimum 1 at c, inside the box [-1, 2]⁴; weights 1 to 1000.
struct Ellipsoid {
  std::vector<Eigen::VectorXd> points;
  double best = INFINITY;
  double operator()(const Eigen::VectorXd& x) {
    points.push_back(x);
    const Eigen::Vector4d c(0.3, -0.5, 1.2, 0.8), w(1.0, 10.0, 100.0, 1000.0);
    const double f = 1.0 + (w.array() * (x.array() - c.array()).square()).sum();
    best = std::min(best, f);
    return f;
  }
};

const Eigen::VectorXd kLower = Eigen::VectorXd::Constant(4, -1.0), kUpper = Eigen::VectorXd::Constant(4, 2.0);

BoxMinimizerSettings settings_for(const std::string& algorithm, int budget, unsigned seed = 1) {
  BoxMinimizerSettings s;
  s.algorithm = algorithm;
  s.max_evaluations = budget;
  s.seed = seed;
  return s;
}

class PopulationMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(PopulationMethod, FindsTheMinimumOfAnIllConditionedQuadraticInsideTheBox) {
  Ellipsoid f;
  const BoxObjective objective = [&f](const Eigen::VectorXd& x) { return f(x); };
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(4, 1.9);
  const BoxMinimizerResult r = minimize_in_box(objective, kLower, kUpper, x0, settings_for(GetParam(), 4000), "");
  EXPECT_FALSE(r.failed) << r.message;
  // The start is the first candidate; every candidate lies in the box.
  ASSERT_FALSE(f.points.empty());
  EXPECT_EQ(f.points.front(), x0);
  for (const Eigen::VectorXd& x : f.points) {
    EXPECT_TRUE((x.array() >= kLower.array()).all() && (x.array() <= kUpper.array()).all()) << x.transpose();
  }
  EXPECT_LE(f.points.size(), 4000u);
  // f(start) = 1 + 1.6² + 10·2.4² + 100·0.7² + 1000·1.1² = 1322.2; the minimum is 1.
  // Observed within 4000 evaluations: 1 + 2.1e-8 (cmaes), 7.2e-8 (xnes), 3.7e-8 (sade), 1
  // to round-off (pso_gen).
  EXPECT_LT(f.best, 1.0 + 1e-6) << GetParam() << ": " << choice_name(r.status) << ", best - 1 = " << f.best - 1.0;
}

TEST_P(PopulationMethod, SpendsWholeGenerationsOfItsBudgetAndRepeatsForASeed) {
  // 40 evaluations in 4 dimensions: a population of 4 + ⌊3 ln 4⌋ = 8 (above every method's
  // minimum), then ⌊(40 − 8) / 8⌋ = 4 generations of 8, 40 in all.
  const int population = pagmo_population_size(GetParam(), 4, 40);
  EXPECT_EQ(population, 8);
  Ellipsoid a, b, c;
  const auto run = [](Ellipsoid& e, unsigned seed) {
    const BoxObjective objective = [&e](const Eigen::VectorXd& x) { return e(x); };
    BoxMinimizerSettings s = settings_for(GetParam(), 40, seed);
    s.relative_tolerance = 0.0;  // no early stop by the cost's tolerance
    return minimize_in_box(objective, kLower, kUpper, Eigen::VectorXd::Constant(4, 1.9), s, "");
  };
  const BoxMinimizerResult ra = run(a, 7);
  run(b, 7);
  run(c, 8);
  EXPECT_EQ(ra.status, TuningStatus::kMaxEvaluations) << choice_name(ra.status);
  EXPECT_EQ(a.points.size(), 40u);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]) << "candidate " << i;
  bool differs = false;
  for (std::size_t i = 1; i < std::min(a.points.size(), c.points.size()); ++i) differs |= a.points[i] != c.points[i];
  EXPECT_TRUE(differs) << "seeds 7 and 8 drew the same candidates";
}

TEST_P(PopulationMethod, PassesOnWhatTheObjectiveThrows) {
  int calls = 0;
  const BoxObjective stops = [&calls](const Eigen::VectorXd& x) {
    if (++calls == 12) throw Interrupted("stopped at call 12");
    return x.squaredNorm();
  };
  EXPECT_THROW(minimize_in_box(stops, kLower, kUpper, Eigen::VectorXd::Zero(4), settings_for(GetParam(), 200), ""),
               Interrupted);
  EXPECT_EQ(calls, 12);
  const BoxObjective fails = [](const Eigen::VectorXd&) -> double { throw std::runtime_error("the cost failed"); };
  EXPECT_THROW(minimize_in_box(fails, kLower, kUpper, Eigen::VectorXd::Zero(4), settings_for(GetParam(), 200), ""),
               std::runtime_error);
}

// pso_gen hands each generation (and its first population) to the batch objective when one
// is given: the same candidates in the same order as one by one through the objective, in
// batches of the population (only whole generations: 45 gives what 40 does), never more
// than the budget;
// the other methods go on through the objective. What the batch throws is passed on.
TEST_P(PopulationMethod, HandsPsoGensGenerationsToTheBatchObjective) {
  const bool pso = GetParam() == "pagmo_pso_gen";
  Ellipsoid serial, batched;
  std::vector<std::size_t> sizes;
  int single_calls = 0;
  for (const int budget : {40, 45}) {
    serial.points.clear();
    batched.points.clear();
    sizes.clear();
    single_calls = 0;
    BoxMinimizerSettings s = settings_for(GetParam(), budget, 5);
    s.relative_tolerance = 0.0;
    const BoxObjective one = [&serial](const Eigen::VectorXd& x) { return serial(x); };
    minimize_in_box(one, kLower, kUpper, Eigen::VectorXd::Constant(4, 1.9), s, "");
    s.batch = [&](const std::vector<Eigen::VectorXd>& points) {
      sizes.push_back(points.size());
      std::vector<double> out;
      for (const Eigen::VectorXd& x : points) out.push_back(batched(x));
      return out;
    };
    const BoxObjective counted = [&](const Eigen::VectorXd& x) {
      ++single_calls;
      return batched(x);
    };
    minimize_in_box(counted, kLower, kUpper, Eigen::VectorXd::Constant(4, 1.9), s, "");
    ASSERT_EQ(batched.points.size(), serial.points.size()) << budget;
    for (std::size_t i = 0; i < serial.points.size(); ++i) EXPECT_EQ(batched.points[i], serial.points[i]) << i;
    EXPECT_LE(batched.points.size(), static_cast<std::size_t>(budget));
    if (pso) {
      EXPECT_EQ(single_calls, 0) << budget;
      // 8 a population: 5 batches of 8 for 40; for 45 the same (a generation the budget does not hold is not begun)
      EXPECT_EQ(sizes, std::vector<std::size_t>(5, 8)) << budget;
    } else {
      EXPECT_TRUE(sizes.empty());
      EXPECT_EQ(single_calls, static_cast<int>(serial.points.size()));
    }
  }
  if (!pso) return;
  BoxMinimizerSettings s = settings_for(GetParam(), 40, 5);
  s.batch = [](const std::vector<Eigen::VectorXd>&) -> std::vector<double> { throw Interrupted("stopped in a batch"); };
  EXPECT_THROW(minimize_in_box([](const Eigen::VectorXd& x) { return x.squaredNorm(); }, kLower, kUpper,
                               Eigen::VectorXd::Zero(4), s, ""),
               Interrupted);
  s.batch = [](const std::vector<Eigen::VectorXd>& points) { return std::vector<double>(points.size() - 1, 0.0); };
  EXPECT_THROW(minimize_in_box([](const Eigen::VectorXd& x) { return x.squaredNorm(); }, kLower, kUpper,
                               Eigen::VectorXd::Zero(4), s, ""),
               Error);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, PopulationMethod, ::testing::ValuesIn(pagmo_algorithms()),
                         [](const auto& info) { return info.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(PopulationMethod);

TEST(PopulationMethods, ABudgetBelowTwoPopulationsIsAClearError) {
  if (!ROBOTUNE_WITH_PAGMO) {
    EXPECT_TRUE(pagmo_algorithms().empty());
    return;
  }
  EXPECT_EQ(pagmo_algorithms(), (std::vector<std::string>{"pagmo_cmaes", "pagmo_xnes", "pagmo_sade", "pagmo_pso_gen"}));
  // 4 + ⌊3 ln n⌋, at least 5 (7 for sade), at most half the budget.
  EXPECT_EQ(pagmo_population_size("pagmo_cmaes", 1, 300), 5);
  EXPECT_EQ(pagmo_population_size("pagmo_cmaes", 14, 300), 11);
  EXPECT_EQ(pagmo_population_size("pagmo_sade", 2, 300), 7);
  EXPECT_EQ(pagmo_population_size("pagmo_cmaes", 14, 12), 6);
  try {
    minimize_in_box([](const Eigen::VectorXd& x) { return x.squaredNorm(); }, kLower, kUpper, Eigen::VectorXd::Zero(4),
                    settings_for("pagmo_sade", 13), "p.yaml: ");
    FAIL() << "a budget of 13 ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: tuning.optimizer = pagmo_sade: a budget of 13 evaluations is below "
                                         "the 14 of its smallest population (7)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace robotune
