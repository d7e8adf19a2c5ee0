// Minimization over a box with NLopt, Ipopt and pagmo2 (tuning/box_minimizer.hpp).

#include "robotune/tuning/box_minimizer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <random>
#include <utility>

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#include "tuning/ipopt_box_minimizer.hpp"
#include "tuning/pagmo_box_minimizer.hpp"
#if ROBOTUNE_WITH_NLOPT
#include <nlopt.hpp>

#include "tuning/nlopt_status.hpp"
#endif

namespace robotune {
namespace {

#if ROBOTUNE_WITH_NLOPT
const std::pair<const char*, nlopt::algorithm> kAlgorithms[] = {
    {"LN_BOBYQA", nlopt::LN_BOBYQA},   {"LN_COBYLA", nlopt::LN_COBYLA}, {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
    {"LN_SBPLX", nlopt::LN_SBPLX},     {"GN_CRS2_LM", nlopt::GN_CRS2_LM}, {"GN_ISRES", nlopt::GN_ISRES}};
const std::pair<const char*, nlopt::algorithm> kGradientAlgorithms[] = {
    {"LD_LBFGS", nlopt::LD_LBFGS}, {"LD_MMA", nlopt::LD_MMA}, {"LD_SLSQP", nlopt::LD_SLSQP}};

struct Callback {
  const BoxGradientObjective* f = nullptr;
  nlopt::opt* opt = nullptr;
  std::exception_ptr interrupted;  // what the objective threw (Interrupted or another error), rethrown
  int calls = 0, budget = 0;
  bool out_of_budget = false;  // NLopt's line searches (LD_LBFGS) can pass maxeval: stopped here
};
#endif

bool listed(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

Eigen::VectorXd random_point_in_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd x(lower.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) x(j) = lower(j) + u(rng) * (upper(j) - lower(j));
  return x;
}

std::vector<std::string> pagmo_algorithms() {
  if (!ROBOTUNE_WITH_PAGMO) return {};
  return {"pagmo_cmaes", "pagmo_xnes", "pagmo_sade", "pagmo_pso_gen"};
}

int pagmo_population_size(const std::string& algorithm, long dimension, int max_evaluations) {
  const int minimum = algorithm == "pagmo_sade" ? 7 : 5;
  if (max_evaluations < 2 * minimum)
    throw Error("tuning.optimizer = " + algorithm + ": a budget of " + std::to_string(max_evaluations) +
                " evaluations is below the " + std::to_string(2 * minimum) +
                " of its smallest population (" + std::to_string(minimum) + ") and one generation");
  const int default_size = 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(std::max(1L, dimension)))));
  return std::min(std::max(default_size, minimum), max_evaluations / 2);
}

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> out;
#if ROBOTUNE_WITH_NLOPT
  for (const auto& a : kAlgorithms) out.emplace_back(a.first);
#endif
  for (const std::string& a : pagmo_algorithms()) out.push_back(a);
  return out;
}

std::vector<std::string> gradient_algorithms() {
  std::vector<std::string> out;
#if ROBOTUNE_WITH_NLOPT
  for (const auto& a : kGradientAlgorithms) out.emplace_back(a.first);
#endif
#if ROBOTUNE_WITH_IPOPT
  out.emplace_back("ipopt");
#endif
  return out;
}

bool is_gradient_algorithm(const std::string& name) { return listed(gradient_algorithms(), name); }

void check_derivative_free_algorithm(const std::string& name, const std::string& where) {
  const std::vector<std::string> all = derivative_free_algorithms();
  if (listed(all, name)) return;
  if (!ROBOTUNE_WITH_PAGMO && name.rfind("pagmo_", 0) == 0)
    throw Error(where + "tuning.optimizer = " + name + ": this robotune was built without pagmo2 (ROBOTUNE_WITH_PAGMO=OFF)");
  if (all.empty())
    throw Error(where + "tuning.optimizer = " + name +
                ": this robotune was built without NLopt (ROBOTUNE_WITH_NLOPT=OFF) and pagmo2 "
                "(ROBOTUNE_WITH_PAGMO=OFF), which the derivative-free tuning of a robot file's problem uses");
  throw Error(where + "tuning.optimizer = " + name + ": not a derivative-free algorithm (" + joined(all) + ")");
}

void check_box_algorithm(const std::string& name, const std::string& where) {
  if (listed(derivative_free_algorithms(), name) || is_gradient_algorithm(name)) return;
  std::vector<std::string> all = derivative_free_algorithms();
  for (const std::string& g : gradient_algorithms()) all.push_back(g);
  std::string missing;
  if (!ROBOTUNE_WITH_NLOPT && (name.rfind("LN_", 0) == 0 || name.rfind("GN_", 0) == 0 || name.rfind("LD_", 0) == 0))
    missing = "; this robotune was built without NLopt (ROBOTUNE_WITH_NLOPT=OFF)";
  if (!ROBOTUNE_WITH_IPOPT && name == "ipopt") missing = "; this robotune was built without Ipopt (ROBOTUNE_WITH_IPOPT=OFF)";
  if (!ROBOTUNE_WITH_PAGMO && name.rfind("pagmo_", 0) == 0)
    missing = "; this robotune was built without pagmo2 (ROBOTUNE_WITH_PAGMO=OFF)";
  throw Error(where + "tuning.optimizer = " + name + ": a robot file's tuning takes one of " +
              (all.empty() ? std::string("nothing (no optimizer is built in)") : joined(all)) + missing);
}

BoxMinimizerResult minimize_in_box(const BoxObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   const Eigen::VectorXd& x0, const BoxMinimizerSettings& settings,
                                   const std::string& where) {
  check_derivative_free_algorithm(settings.algorithm, where);
  return minimize_in_box([&f](const Eigen::VectorXd& x, Eigen::VectorXd*) { return f(x); }, lower, upper, x0,
                         settings, where);
}

BoxMinimizerResult minimize_in_box(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                   const BoxMinimizerSettings& settings, const std::string& where) {
  check_box_algorithm(settings.algorithm, where);
  const long dim = x0.size();
  if (lower.size() != dim || upper.size() != dim || dim == 0)
    throw Error(where + "minimize_in_box: the box and the start differ in size or are empty");
  if (settings.algorithm == "ipopt") return minimize_in_box_ipopt(f, lower, upper, x0, settings);
  if (listed(pagmo_algorithms(), settings.algorithm)) {
    try {
      pagmo_population_size(settings.algorithm, dim, settings.max_evaluations);
    } catch (const Error& e) {
      throw Error(where + e.what());
    }
    return minimize_in_box_pagmo(f, lower, upper, x0, settings);
  }
  BoxMinimizerResult result;
#if ROBOTUNE_WITH_NLOPT
  nlopt::algorithm algorithm = nlopt::LN_BOBYQA;
  for (const auto& a : kAlgorithms)
    if (settings.algorithm == a.first) algorithm = a.second;
  for (const auto& a : kGradientAlgorithms)
    if (settings.algorithm == a.first) algorithm = a.second;
  nlopt::opt opt(algorithm, static_cast<unsigned>(dim));
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + dim));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + dim));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_ftol_rel(settings.relative_tolerance);
  nlopt::srand(settings.seed);
  Callback cb{&f, &opt, nullptr, 0, settings.max_evaluations, false};
  opt.set_min_objective(
      [](unsigned n, const double* x, double* grad, void* data) -> double {
        auto* c = static_cast<Callback*>(data);
        if (c->calls >= c->budget) {
          c->out_of_budget = true;
          c->opt->force_stop();
          return HUGE_VAL;
        }
        ++c->calls;
        try {
          if (!grad) return (*c->f)(Eigen::Map<const Eigen::VectorXd>(x, n), nullptr);
          Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
          const double value = (*c->f)(Eigen::Map<const Eigen::VectorXd>(x, n), &g);
          Eigen::Map<Eigen::VectorXd>(grad, n) = g;
          return value;
        } catch (...) {  // NLopt would turn it into a bare NLOPT_FAILURE
          c->interrupted = std::current_exception();
          c->opt->force_stop();
          return HUGE_VAL;
        }
      },
      &cb);
  std::vector<double> x(x0.data(), x0.data() + dim);
  for (long j = 0; j < dim; ++j) x[j] = std::min(std::max(x[j], lower(j)), upper(j));
  double value = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    result.status = nlopt_status(r);  // a forced stop is thrown (nlopt::forced_stop), not returned
  } catch (const nlopt::roundoff_limited&) {
    result.status = TuningStatus::kRoundoffLimited;
  } catch (const nlopt::forced_stop&) {
    result.status = TuningStatus::kInterrupted;
  } catch (const std::exception& e) {
    if (cb.interrupted) std::rethrow_exception(cb.interrupted);
    result.status = TuningStatus::kFailure;
    result.message = e.what();
    result.failed = true;
  }
  if (cb.interrupted) std::rethrow_exception(cb.interrupted);
  if (cb.out_of_budget) result.status = TuningStatus::kMaxEvaluations;
#else
  (void)f;
#endif
  return result;
}

}  // namespace robotune
