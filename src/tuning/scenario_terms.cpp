// Scenario terms (scenario_terms.hpp): the threads' distributor, a batch's pairs and the
// reduction of a robot file's terms.

#include "robotune/tuning/scenario_terms.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <thread>

#include "robotune/error.hpp"

namespace robotune {

ScenarioDistributor scenario_threads(int threads) {
  return [threads](const Eigen::VectorXd&, bool, int scenarios, const ScenarioRunner& here) {
    const int workers = std::max(1, std::min(threads, scenarios));
    const auto share = [&](int w) {
      std::vector<int> mine;
      for (int i = w; i < scenarios; i += workers) mine.push_back(i);
      return mine;
    };
    if (workers == 1) return here(share(0));
    std::vector<ScenarioTerm> all(static_cast<std::size_t>(scenarios));
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(workers));
    try {
      for (int w = 0; w < workers; ++w)
        pool.emplace_back([&, w] {
          try {
            const std::vector<int> mine = share(w);
            std::vector<ScenarioTerm> terms = here(mine);
            for (std::size_t k = 0; k < mine.size(); ++k) all[static_cast<std::size_t>(mine[k])] = std::move(terms[k]);
          } catch (...) {
            errors[static_cast<std::size_t>(w)] = std::current_exception();
          }
        });
    } catch (...) {  // a thread that could not start: the started ones finish first
      for (std::thread& t : pool) t.join();
      throw;
    }
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
      if (e) std::rethrow_exception(e);
    return all;
  };
}

std::vector<ScenarioTerm> batch_scenario_terms(
    const Eigen::VectorXd& points, int dimension, int scenarios, const std::vector<int>& pairs,
    const std::function<std::vector<ScenarioTerm>(const Eigen::VectorXd& x, const std::vector<int>& indices)>&
        terms_at) {
  if (dimension < 0 || scenarios < 1 || points.size() % std::max(1, dimension) != 0)
    throw Error("batch_scenario_terms: " + std::to_string(points.size()) + " coordinates are no batch of points of " +
                std::to_string(dimension) + " with " + std::to_string(scenarios) + " scenarios");
  const long count = dimension > 0 ? static_cast<long>(points.size() / dimension) : 1;
  std::vector<ScenarioTerm> out;
  out.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size();) {
    const int pair = pairs[k];
    if (pair < 0 || pair >= count * scenarios)
      throw Error("batch_scenario_terms: pair " + std::to_string(pair) + " of a batch of " + std::to_string(count) +
                  " points with " + std::to_string(scenarios) + " scenarios");
    const int point = pair / scenarios;
    std::vector<int> indices;
    for (; k < pairs.size() && pairs[k] >= 0 && pairs[k] / scenarios == point; ++k) indices.push_back(pairs[k] % scenarios);
    std::vector<ScenarioTerm> terms = terms_at(points.segment(static_cast<Eigen::Index>(point) * dimension, dimension), indices);
    if (terms.size() != indices.size())
      throw Error("batch_scenario_terms: " + std::to_string(terms.size()) + " terms for " + std::to_string(indices.size()) +
                  " scenarios");
    for (ScenarioTerm& t : terms) out.push_back(std::move(t));
  }
  return out;
}

double reduce_scenario_terms(const std::vector<ScenarioTerm>& terms, bool worst, Eigen::VectorXd* gradient) {
  if (terms.empty()) throw Error("reduce_scenario_terms: no scenario terms");
  const Eigen::Index dim = terms.front().gradient.size();
  if (gradient)
    for (const ScenarioTerm& t : terms)
      if (t.gradient.size() != dim)
        throw Error("reduce_scenario_terms: the terms' gradients differ in size or are missing");
  if (worst) {  // the first largest, as `if (j > agg) agg = j` from -inf
    std::size_t at = 0;
    double cost = -std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < terms.size(); ++s)
      if (terms[s].cost > cost) {
        cost = terms[s].cost;
        at = s;
      }
    if (gradient) *gradient = terms[at].gradient;
    return cost;
  }
  // The mean as the serial loop sums it: agg += j / S, where a ceres::Jet divides value and
  // derivatives by multiplying with 1/S and a double divides.
  const double count = static_cast<double>(terms.size());
  double cost = 0.0;
  if (!gradient) {
    for (const ScenarioTerm& t : terms) cost += t.cost / count;
    return cost;
  }
  const double inverse = 1.0 / count;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
  for (const ScenarioTerm& t : terms) {
    // Products in statements of their own, as the Jet's operator/ makes them: a compiler that
    // fuses a multiply-add within an expression (clang's default) cannot fuse these either.
    const double share = t.cost * inverse;
    cost += share;
    for (Eigen::Index j = 0; j < dim; ++j) {
      const double d = t.gradient(j) * inverse;
      g(j) += d;
    }
  }
  *gradient = std::move(g);
  return cost;
}

}  // namespace robotune
