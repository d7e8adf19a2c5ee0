// Gain tuning: the exact gradient against finite differences, the scenario aggregate
// against single runs, reproducible costs, bounds and constraints, and every backend on
// one small problem against an independent grid search.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "robotune/io/atomic_file.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/tuning/box_minimizer.hpp"
#include "robotune/tuning/gains_file.hpp"
#include "robotune/tuning/optimizer.hpp"

namespace robotune {
namespace {

// The seed tuning problem over 1 s of the path (fast), optionally with two shared gains.
Problem small_problem(bool two_gains) {
  Problem p = seed_problem();
  p.simulation.duration = 1.0;
  if (two_gains) p.tuning.free = {{"kp_shared", 10, 5000, true}, {"kd_shared", 1, 500, true}};
  return p;
}

// How a tuning ended is one closed set for every optimizer: the box minimizer of the chains'
// tuning says what the SCARA's optimizers say (NLopt's codes through one mapping).
TEST(TuningStatus, OneVocabularyNamedOnceAndClassified) {
  for (const std::string& name : choice_names<TuningStatus>())
    EXPECT_EQ(choice_name(parse_choice<TuningStatus>(name, "status")), name);
  EXPECT_EQ(choice_names<TuningStatus>().size(), 15u);
  for (TuningStatus s : {TuningStatus::kSuccess, TuningStatus::kConverged, TuningStatus::kAcceptable})
    EXPECT_TRUE(tuning_converged(s)) << choice_name(s);
  for (TuningStatus s : {TuningStatus::kMaxEvaluations, TuningStatus::kInterrupted, TuningStatus::kFailure})
    EXPECT_FALSE(tuning_converged(s)) << choice_name(s);
  for (TuningStatus s : {TuningStatus::kFailure, TuningStatus::kInvalidNumber, TuningStatus::kStepError})
    EXPECT_TRUE(tuning_failed(s)) << choice_name(s);
  for (TuningStatus s : {TuningStatus::kMaxEvaluations, TuningStatus::kInterrupted, TuningStatus::kRoundoffLimited})
    EXPECT_FALSE(tuning_failed(s)) << choice_name(s);

  // A quadratic bowl (minimum 1 at x = 0.3) in a box: the box minimizer stops by its own test
  // within a budget of 500 (observed: roundoff_limited, BOBYQA's trust region at round-off)
  // and reports the budget when it is 3 (BOBYQA's first model needs 5 points).
  const BoxObjective bowl = [](const Eigen::VectorXd& x) { return 1.0 + (x.array() - 0.3).square().sum(); };
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(2, -1.0), upper = Eigen::VectorXd::Constant(2, 1.0);
  BoxMinimizerSettings settings;
  settings.algorithm = "LN_BOBYQA";
  settings.max_evaluations = 500;
  const BoxMinimizerResult done = minimize_in_box(bowl, lower, upper, Eigen::VectorXd::Constant(2, 0.9), settings, "");
  EXPECT_NE(done.status, TuningStatus::kMaxEvaluations) << choice_name(done.status);
  EXPECT_FALSE(tuning_failed(done.status)) << choice_name(done.status);
  EXPECT_FALSE(done.failed);
  EXPECT_TRUE(done.message.empty()) << done.message;
  settings.max_evaluations = 3;
  const BoxMinimizerResult cut = minimize_in_box(bowl, lower, upper, Eigen::VectorXd::Constant(2, 0.9), settings, "");
  EXPECT_EQ(cut.status, TuningStatus::kMaxEvaluations) << choice_name(cut.status);
}

TEST(TuningObjective, ExactGradientMatchesFiniteDifferences) {
  TuningObjective objective(small_problem(false));
  const GainSpace& space = objective.space();
  ASSERT_EQ(space.size(), 10);
  Eigen::VectorXd x = space.to_x(space.baseline());
  x(2) += 0.3;  // kp3 off its baseline
  x(9) -= 0.2;  // eps
  const TuningEvaluationResult r = objective.evaluate_with_gradient(x);
  for (int j = 0; j < space.size(); ++j) {
    const double h = 1e-5;
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const double fd = (objective.evaluate(xp).value - objective.evaluate(xm).value) / (2 * h);
    // Central differences with h = 1e-5 carry a truncation error h² |f⁽³⁾|/6 and a round-off
    // error of about 1e-16 |f| / h = 1e-11 |f|: 1e-4 relative plus 1e-6 |f| bounds both.
    EXPECT_NEAR(r.gradient(j), fd, 1e-4 * std::abs(fd) + 1e-6 * std::abs(r.value)) << space.parameters()[j].name;
  }
  EXPECT_EQ(objective.gradient_evaluations(), 1);
}

TEST(TuningObjective, ScenarioMeanIsTheMeanOfSingleRunsAndWorstIsTheMax) {
  Problem p = small_problem(true);
  p.tuning.scenarios = {{0.0, 1.0, 3}, {2.5, 1.0, 4}, {5.0, 1.1, 5}};
  TuningObjective mean(p);
  p.tuning.aggregate = ScenarioAggregate::kWorst;
  TuningObjective worst(p);
  const ControllerGains<double, 4> g = mean.space().baseline();
  double sum = 0, top = 0;
  for (const Scenario& s : p.tuning.scenarios) {
    Problem single = p;
    single.tuning.scenarios = {s};
    const double c = TuningObjective(single).evaluate_gains(g).cost;
    sum += c;
    top = std::max(top, c);
  }
  EXPECT_NEAR(mean.evaluate_gains(g).cost, sum / 3, 1e-14 * sum);
  EXPECT_NEAR(worst.evaluate_gains(g).cost, top, 1e-14 * top);
}

TEST(TuningObjective, ResultsDoNotDependOnTheNumberOfThreads) {
  Problem p = small_problem(false);
  for (int s = 0; s < 5; ++s) p.tuning.scenarios.push_back({1.0 * s, 1.0, 30u + s});
  TuningObjective objective(p);
  const Eigen::VectorXd x = objective.space().to_x(objective.space().baseline()).array() + 0.05;
  objective.set_threads(1);
  const TuningEvaluationResult one = objective.evaluate_with_gradient(x);
  objective.set_threads(2);
  const TuningEvaluationResult two = objective.evaluate_with_gradient(x);
  objective.set_threads(5);
  const TuningEvaluationResult five = objective.evaluate_with_gradient(x);
  EXPECT_EQ(one.cost, two.cost);
  EXPECT_EQ(one.cost, five.cost);
  EXPECT_EQ(one.scenario_costs, five.scenario_costs);
  EXPECT_EQ((one.gradient - two.gradient).norm(), 0.0);
}

TEST(TuningObjective, OneFailingScenarioDoesNotStopTheOthers) {
  Problem p = small_problem(true);
  p.simulation.saturate = false;
  // The third plant is 50 times lighter than the model: the 500 Hz loop sees 50 times its
  // gains and diverges.
  p.tuning.scenarios = {{5.0, 1.0, 1}, {2.0, 1.0, 2}, {0.1, 0.02, 3}};
  TuningObjective objective(p);
  const TuningEvaluationResult r = objective.evaluate_gains(objective.space().baseline());
  ASSERT_EQ(r.scenario_costs.size(), 3u);
  EXPECT_EQ(r.failed, 1);
  EXPECT_NE(r.note.find("diverged"), std::string::npos) << r.note;
  // Observed: 1.43e-4 and 7.7e-5 for the two that run, 4.8e4 (the divergence penalty) for
  // the third. A healthy 1 s run of this controller costs O(1e-4): 1e-2 is a factor 70 above,
  // and the penalty is more than 8 orders above it.
  EXPECT_GT(r.scenario_costs[2], 50 * r.scenario_costs[0]);
  EXPECT_LT(r.scenario_costs[0], 1e-2);
  EXPECT_LT(r.scenario_costs[1], 1e-2);
}

TEST(TuningObjective, DivergingCandidateGetsAFinitePenaltyAndANote) {
  Problem p = small_problem(true);
  p.simulation.saturate = false;  // saturation would bound the runaway
  TuningObjective objective(p);
  Eigen::VectorXd x(2);
  x << std::log10(5000.0), std::log10(1.0);  // K_P at its bound, almost no damping, 500 Hz
  ControllerGains<double, 4> g = objective.space().to_gains(x.data());
  g.kp *= 200;  // far outside the box: the sampled loop diverges
  g.kd *= 200;
  const TuningEvaluationResult r = objective.evaluate_gains(g);
  EXPECT_GT(r.failed, 0);
  EXPECT_TRUE(std::isfinite(r.cost));
  // The penalty (observed 5.5e7) must dominate any real cost (baseline 1.4e-4).
  EXPECT_GT(r.cost, 50 * objective.baseline_cost());
  EXPECT_FALSE(r.note.empty());
}

TEST(Tuning, TunedGainsReproduceTheirCostThroughTheGainsFile) {
  const Problem p = small_problem(false);
  TuningObjective objective(p);
  TuningSettings s;
  s.max_evaluations = 80;
  const TuningResult r = make_optimizer("LN_BOBYQA")->minimize(objective, s);
  EXPECT_LT(r.best_cost, r.baseline_cost);
  EXPECT_EQ(objective.evaluate_gains(r.best_gains).cost, r.best_cost);
  const std::string path = ::testing::TempDir() + "robotune_gains.yaml";
  write_gains_file(path, {"<seed>", ControllerType::kRobust, "LN_BOBYQA", r.baseline_cost, r.best_cost, r.best_gains});
  const GainsFile back = load_gains_file(path);
  EXPECT_NEAR(objective.evaluate_gains(back.gains).cost, r.best_cost, 1e-12 * r.best_cost);
  // Every candidate stayed inside the box.
  const Eigen::VectorXd lo = objective.space().lower(), hi = objective.space().upper();
  for (const HistoryEntry& h : r.history) {
    EXPECT_TRUE((h.x.array() >= lo.array() - 1e-12).all());
    EXPECT_TRUE((h.x.array() <= hi.array() + 1e-12).all());
  }
}

// The best feasible point along ρ alone, with K_P, K_D and ε at the baseline: a log-spaced
// grid of 61 values over ρ's box. An independent reference that optimizers moving all four
// gains under the constraint must at least match.
double best_feasible_cost_along_rho(const Problem& p, double lo, double hi) {
  TuningObjective objective(p);
  ControllerGains<double, 4> g = objective.space().baseline();
  double best = INFINITY;
  for (int k = 0; k <= 60; ++k) {
    g.rho = lo * std::pow(hi / lo, k / 60.0);
    const TuningEvaluationResult e = objective.evaluate_gains(g);
    if (e.peak_command_ratio.maxCoeff() <= 1.0) best = std::min(best, e.cost);
  }
  return best;
}

TEST(Tuning, InequalityConstraintOnThePeakCommandIsRespected) {
  Problem p = small_problem(false);
  // ρ and ε free with shared K_P, K_D; the baseline's robust term (ρ/ε = 1167 on noisy
  // measurements) commands far more than τmax, so the constraint is active.
  p.tuning.free = {{"kp_shared", 10, 5000, true}, {"kd_shared", 1, 500, true},
                   {"rho", 1, 1000, true}, {"eps", 1e-3, 10, true}};
  const double reference = best_feasible_cost_along_rho(p, 1, 1000);
  ASSERT_TRUE(std::isfinite(reference));
  const std::vector<std::string> built = optimizer_names();
  for (const char* name : {"LN_COBYLA", "LD_SLSQP", "ipopt"}) {
    if (std::find(built.begin(), built.end(), name) == built.end()) continue;  // backend off
    TuningObjective objective(p);
    TuningSettings s;
    s.max_evaluations = 150;
    s.constraints = true;
    const TuningResult r = make_optimizer(name)->minimize(objective, s);
    const TuningEvaluationResult e = objective.evaluate_gains(r.best_gains);
    // Feasible within the solvers' constraint tolerances: NLopt's 1e-6 (nlopt_optimizer.cpp)
    // and Ipopt's default constr_viol_tol 1e-4. Observed 0.66 for all three: the constraint
    // is active at the baseline, not at the optimum.
    EXPECT_LE(e.peak_command_ratio.maxCoeff(), 1.0 + 1e-4) << name << ": " << r.brief_report();
    // A real improvement, not the baseline that finish_result keeps when nothing is better:
    // at least as good as the best feasible ρ-only point (observed 1.093e-4 against the
    // reference 1.283e-4 and the baseline 1.427e-4).
    EXPECT_TRUE(r.improved) << name;
    EXPECT_LE(r.best_cost, reference) << name << ": " << r.brief_report();
  }
}

// One small problem, one tolerance, every backend: two shared gains over 1 s, against the
// minimum of a grid search refined around its best cell.
class EveryBackend : public ::testing::TestWithParam<std::string> {
 protected:
  static double reference_minimum() {
    static double best = [] {
      TuningObjective objective(small_problem(true));
      const Eigen::VectorXd lo = objective.space().lower(), hi = objective.space().upper();
      Eigen::VectorXd x(2), bx(2);
      double b = INFINITY;
      for (double span = 1.0, n = 24; span > 1e-3; span /= 6, n = 12) {
        const Eigen::VectorXd c = std::isfinite(b) ? bx : Eigen::VectorXd(0.5 * (lo + hi));
        const Eigen::VectorXd a = std::isfinite(b) ? Eigen::VectorXd((c.array() - span).max(lo.array()))
                                                   : lo;
        const Eigen::VectorXd e = std::isfinite(b) ? Eigen::VectorXd((c.array() + span).min(hi.array()))
                                                   : hi;
        for (int i = 0; i <= n; ++i)
          for (int k = 0; k <= n; ++k) {
            x << a(0) + (e(0) - a(0)) * i / n, a(1) + (e(1) - a(1)) * k / n;
            const double f = objective.evaluate_gains(objective.space().to_gains(x.data())).cost;
            if (f < b) { b = f; bx = x; }
          }
      }
      return b;
    }();
    return best;
  }
};

TEST_P(EveryBackend, ReachesTheGridMinimumOfASmallProblem) {
  TuningObjective objective(small_problem(true));
  TuningSettings s;
  const bool global = GetParam().rfind("GN_", 0) == 0 || GetParam().rfind("pagmo_", 0) == 0;
  s.max_evaluations = global ? 1500 : 300;
  const TuningResult r = make_optimizer(GetParam())->minimize(objective, s);
  EXPECT_LT(r.best_cost, r.baseline_cost) << r.brief_report();
  // Within 2 % of the refined grid minimum: observed 1.0000 for the local methods and
  // ipopt, 1.0003 for GN_ISRES within its 1500 evaluations.
  EXPECT_LT(r.best_cost, 1.02 * reference_minimum()) << r.brief_report();
  EXPECT_LE(r.simulations, s.max_evaluations + 2);
  if (make_optimizer(GetParam())->uses_gradient()) EXPECT_GT(r.gradient_evaluations, 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, EveryBackend, ::testing::ValuesIn(optimizer_names()),
                         [](const auto& info) { return info.param; });

TEST(Tuning, UnknownOptimizerSuggestsTheClosest) {
  try {
    make_optimizer("LN_BOBYQ");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'LN_BOBYQA'"), std::string::npos);
  }
}

}  // namespace
}  // namespace robotune
