// pagmo2's population methods on a box (tuning/pagmo_box_minimizer.hpp).

#include "tuning/pagmo_box_minimizer.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <memory>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

namespace robotune {
namespace {

// Thrown through pagmo's evolve to stop it: the objective threw (its exception is kept), or
// the budget is spent.
struct StopEvolution {};

// What the copies pagmo makes of the problem share: the objective, its call count, and what
// it threw.
struct Shared {
  const BoxGradientObjective* f = nullptr;
  const BoxBatchObjective* batch = nullptr;  // pso_gen's generations (null: one by one)
  int calls = 0, budget = 0;
  std::exception_ptr thrown;
  bool out_of_budget = false;
  pagmo::vector_double best_x;  // the best point so far (a restart's start)
  double best = 0.0;

  void keep(const pagmo::vector_double& x, double value) {
    if (best_x.empty() || value < best) {
      best = value;
      best_x = x;
    }
  }
};

// The user-defined problem: a single objective over the box.
struct BoxProblem {
  Shared* shared = nullptr;
  pagmo::vector_double lower, upper;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (shared->calls >= shared->budget) {
      shared->out_of_budget = true;
      throw StopEvolution{};
    }
    ++shared->calls;
    try {
      const double value =
          (*shared->f)(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())), nullptr);
      shared->keep(x, value);
      return {value};
    } catch (...) {
      shared->thrown = std::current_exception();
      throw StopEvolution{};
    }
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower, upper}; }
  std::string get_name() const { return "robotune box objective"; }
};

// The points the budget still holds of `points` through the batch objective, counted and kept
// in order; throws StopEvolution when the budget ends before the last point or the objective
// throws (its exception kept).
std::vector<double> batch_values(Shared& shared, const std::vector<pagmo::vector_double>& points) {
  const std::size_t take = std::min(points.size(), static_cast<std::size_t>(std::max(0, shared.budget - shared.calls)));
  if (take == 0) {
    shared.out_of_budget = true;
    throw StopEvolution{};
  }
  std::vector<Eigen::VectorXd> xs;
  xs.reserve(take);
  for (std::size_t i = 0; i < take; ++i)
    xs.push_back(Eigen::Map<const Eigen::VectorXd>(points[i].data(), static_cast<Eigen::Index>(points[i].size())));
  std::vector<double> values;
  try {
    values = (*shared.batch)(xs);
    if (values.size() != take)
      throw Error("the batch objective returned " + std::to_string(values.size()) + " values for " +
                  std::to_string(take) + " points");
  } catch (...) {
    shared.thrown = std::current_exception();
    throw StopEvolution{};
  }
  shared.calls += static_cast<int>(take);
  for (std::size_t i = 0; i < take; ++i) shared.keep(points[i], values[i]);
  if (take < points.size()) {  // the budget ends within this batch
    shared.out_of_budget = true;
    throw StopEvolution{};
  }
  return values;
}

// The batch evaluator of pso_gen's generations: the candidates as one batch through the batch
// objective, or in order through the problem (and so through the objective's counting and
// best-point bookkeeping) without one.
struct GenerationBatch {
  Shared* shared = nullptr;

  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& batch) const {
    const std::size_t n = p.get_nx(), count = batch.size() / n;
    std::vector<pagmo::vector_double> points;
    points.reserve(count);
    for (std::size_t i = 0; i < count; ++i)
      points.emplace_back(batch.begin() + static_cast<long>(i * n), batch.begin() + static_cast<long>((i + 1) * n));
    pagmo::vector_double out;
    out.reserve(count * p.get_nf());
    if (!*shared->batch) {
      for (const pagmo::vector_double& x : points) {
        const pagmo::vector_double f = p.fitness(x);
        out.insert(out.end(), f.begin(), f.end());
      }
      return out;
    }
    const std::vector<double> values = batch_values(*shared, points);
    return pagmo::vector_double(values.begin(), values.end());
  }
  std::string get_name() const { return "robotune generation batch"; }
};

pagmo::algorithm make_algorithm(const std::string& name, unsigned generations, double tolerance, unsigned seed,
                                Shared* shared) {
  // Tolerances on the (normalized, order-one) cost and on x; force_bounds keeps every
  // candidate of the evolution strategies inside the box, as the objective requires.
  if (name == "pagmo_cmaes")
    return pagmo::algorithm{pagmo::cmaes(generations, -1, -1, -1, -1, 0.5, tolerance, 1e-6, false, true, seed)};
  if (name == "pagmo_xnes")
    return pagmo::algorithm{pagmo::xnes(generations, -1, -1, -1, -1, tolerance, 1e-6, false, true, seed)};
  if (name == "pagmo_sade") return pagmo::algorithm{pagmo::sade(generations, 2u, 1u, tolerance, 1e-6, false, seed)};
  pagmo::pso_gen pso(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed);
  pso.set_bfe(pagmo::bfe{GenerationBatch{shared}});
  return pagmo::algorithm{std::move(pso)};
}

}  // namespace

BoxMinimizerResult minimize_in_box_pagmo(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                         const BoxMinimizerSettings& settings) {
  const long dim = x0.size();
  const int population = pagmo_population_size(settings.algorithm, dim, settings.max_evaluations);
  Shared shared{&f, &settings.batch, 0, settings.max_evaluations, nullptr, false, {}, 0.0};
  BoxProblem udp{&shared, pagmo::vector_double(lower.data(), lower.data() + dim),
                 pagmo::vector_double(upper.data(), upper.data() + dim)};
  pagmo::vector_double start(x0.data(), x0.data() + dim);
  for (long j = 0; j < dim; ++j) start[j] = std::min(std::max(start[j], lower(j)), upper(j));
  BoxMinimizerResult result;
  result.status = TuningStatus::kMaxEvaluations;
  try {
    const pagmo::problem problem{udp};
    // A run that stops at its own tolerances with budget left restarts from the best point
    // so far with fresh random points (a new seed), until the budget holds no population and
    // one generation more.
    for (unsigned round = 0;; ++round) {
      const int left = settings.max_evaluations - shared.calls;
      const int first = round == 0 ? population : population - 1;  // evaluations of the first population
      if (left < first + population) break;
      const unsigned generations = static_cast<unsigned>((left - first) / population);
      const unsigned seed = settings.seed + 7919u * round;
      // The start (the best point so far on a restart, with its known cost) first, then
      // random points of the box (pagmo's generator, from the seed).
      const int before = shared.calls;
      pagmo::population pop{problem, 0u, seed};
      // pso_gen with a batch objective: the first population's points are pushed in the same
      // order (pagmo draws an individual's ID on each push), then evaluated as one batch.
      const bool batched = settings.algorithm == "pagmo_pso_gen" && settings.batch;
      const auto add = [&](const pagmo::vector_double& x) {
        if (batched) pop.push_back(x, {std::numeric_limits<double>::infinity()});  // never the champion
        else pop.push_back(x);
      };
      if (round == 0) add(start);
      else pop.push_back(shared.best_x, {shared.best});
      for (int i = 1; i < population; ++i) add(pop.random_decision_vector());
      if (batched) {
        const std::size_t from = round == 0 ? 0 : 1;
        const std::vector<pagmo::vector_double> points(pop.get_x().begin() + static_cast<long>(from), pop.get_x().end());
        const std::vector<double> values = batch_values(shared, points);
        for (std::size_t i = 0; i < values.size(); ++i) pop.set_xf(from + i, points[i], {values[i]});
      }
      make_algorithm(settings.algorithm, generations, settings.relative_tolerance, seed + 1, &shared).evolve(pop);
      if (shared.calls - before == first + population * static_cast<int>(generations)) break;  // the whole budget
      result.status = TuningStatus::kConverged;  // stopped at its tolerances: restart if the budget allows
    }
  } catch (const StopEvolution&) {
    if (shared.thrown) std::rethrow_exception(shared.thrown);
    result.status = TuningStatus::kMaxEvaluations;
  } catch (const std::exception& e) {
    if (shared.thrown) std::rethrow_exception(shared.thrown);
    result.status = TuningStatus::kFailure;
    result.message = std::string("pagmo2: ") + e.what();
    result.failed = true;
  }
  if (result.status == TuningStatus::kConverged && settings.max_evaluations - shared.calls < population)
    result.status = TuningStatus::kMaxEvaluations;  // restarts took the budget
  return result;
}

}  // namespace robotune
