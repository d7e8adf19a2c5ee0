// Derivative-free minimization over a box with NLopt (tuning/box_minimizer.hpp).

#include "robotune/tuning/box_minimizer.hpp"

#include <cmath>
#include <exception>
#include <random>
#include <utility>

#include "robotune/config.hpp"
#include "robotune/error.hpp"
#include "robotune/io/interrupt.hpp"
#if ROBOTUNE_WITH_NLOPT
#include <nlopt.hpp>
#endif

namespace robotune {
namespace {

#if ROBOTUNE_WITH_NLOPT
const std::pair<const char*, nlopt::algorithm> kAlgorithms[] = {
    {"LN_BOBYQA", nlopt::LN_BOBYQA},   {"LN_COBYLA", nlopt::LN_COBYLA}, {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
    {"LN_SBPLX", nlopt::LN_SBPLX},     {"GN_CRS2_LM", nlopt::GN_CRS2_LM}, {"GN_ISRES", nlopt::GN_ISRES}};

struct Callback {
  const BoxObjective* f = nullptr;
  nlopt::opt* opt = nullptr;
  std::exception_ptr interrupted;
};
#endif

}  // namespace

Eigen::VectorXd random_point_in_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd x(lower.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) x(j) = lower(j) + u(rng) * (upper(j) - lower(j));
  return x;
}

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> out;
#if ROBOTUNE_WITH_NLOPT
  for (const auto& a : kAlgorithms) out.emplace_back(a.first);
#endif
  return out;
}

void check_derivative_free_algorithm(const std::string& name, const std::string& where) {
#if ROBOTUNE_WITH_NLOPT
  for (const auto& a : kAlgorithms)
    if (name == a.first) return;
  throw Error(where + "tuning.optimizer = " + name +
              ": a robot file's tuning takes a derivative-free NLopt algorithm so far (LN_BOBYQA, LN_COBYLA, "
              "LN_NELDERMEAD, LN_SBPLX, GN_CRS2_LM, GN_ISRES); Ipopt and the gradient-based LD_ methods need the "
              "exact gradient, which is the SCARA's so far");
#else
  throw Error(where + "tuning.optimizer = " + name +
              ": this robotune was built without NLopt (ROBOTUNE_WITH_NLOPT=OFF), which the tuning of a robot "
              "file's problem uses");
#endif
}

BoxMinimizerResult minimize_in_box(const BoxObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   const Eigen::VectorXd& x0, const BoxMinimizerSettings& settings,
                                   const std::string& where) {
  check_derivative_free_algorithm(settings.algorithm, where);
  const long dim = x0.size();
  if (lower.size() != dim || upper.size() != dim || dim == 0)
    throw Error(where + "minimize_in_box: the box and the start differ in size or are empty");
  BoxMinimizerResult result;
#if ROBOTUNE_WITH_NLOPT
  nlopt::algorithm algorithm = nlopt::LN_BOBYQA;
  for (const auto& a : kAlgorithms)
    if (settings.algorithm == a.first) algorithm = a.second;
  nlopt::opt opt(algorithm, static_cast<unsigned>(dim));
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + dim));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + dim));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_ftol_rel(settings.relative_tolerance);
  nlopt::srand(settings.seed);
  Callback cb{&f, &opt, nullptr};
  opt.set_min_objective(
      [](unsigned n, const double* x, double*, void* data) -> double {
        auto* c = static_cast<Callback*>(data);
        try {
          return (*c->f)(Eigen::Map<const Eigen::VectorXd>(x, n));
        } catch (const Interrupted&) {
          c->interrupted = std::current_exception();
          c->opt->force_stop();
          return HUGE_VAL;
        }
      },
      &cb);
  std::vector<double> x(x0.data(), x0.data() + dim);
  double value = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, value);
    result.status = r == nlopt::MAXEVAL_REACHED ? "max_evaluations" : r == nlopt::FORCED_STOP ? "interrupted" : "converged";
  } catch (const nlopt::roundoff_limited&) {
    result.status = "roundoff_limited";
  } catch (const nlopt::forced_stop&) {
    result.status = "interrupted";
  } catch (const std::exception& e) {
    if (cb.interrupted) std::rethrow_exception(cb.interrupted);
    result.status = std::string("failure (") + e.what() + ")";
    result.failed = true;
  }
  if (cb.interrupted) std::rethrow_exception(cb.interrupted);
#else
  (void)f;
#endif
  return result;
}

}  // namespace robotune
