// NLopt backend: derivative-free (LN_*), global (GN_*) and gradient-based (LD_*) algorithms
// on J / J(baseline) over the box of the gain space. COBYLA, ISRES, SLSQP and MMA take the
// peak-command limits as inequality constraints when asked; the others use the penalty.

#include <chrono>
#include <cmath>
#include <nlopt.hpp>

#include "robotune/error.hpp"
#include "robotune/tuning/optimizer.hpp"
#include "tuning/nlopt_status.hpp"

namespace robotune {
namespace {

class NloptOptimizer final : public Optimizer {
 public:
  explicit NloptOptimizer(std::string algorithm) : name_(std::move(algorithm)) {}
  std::string name() const override { return name_; }
  bool uses_gradient() const override { return name_.rfind("LD_", 0) == 0; }
  bool supports_constraints() const override {
    return name_ == "LN_COBYLA" || name_ == "GN_ISRES" || name_ == "LD_SLSQP" || name_ == "LD_MMA";
  }
  TuningResult minimize(TuningObjective& objective, const TuningSettings& settings) override;

 private:
  std::string name_;
};

nlopt::algorithm algorithm_of(const std::string& name) {
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  if (name == "LN_NELDERMEAD") return nlopt::LN_NELDERMEAD;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  if (name == "LD_LBFGS") return nlopt::LD_LBFGS;
  if (name == "LD_SLSQP") return nlopt::LD_SLSQP;
  if (name == "LD_MMA") return nlopt::LD_MMA;
  throw Error("unknown NLopt algorithm '" + name + "'");
}

// The callbacks' shared state: the objective and a cache of the last evaluation, so that
// constraints asked for at the point just evaluated cost no simulation.
struct Context {
  TuningObjective* objective = nullptr;
  nlopt::opt* opt = nullptr;
  bool gradient = false;
  bool stopped = false;
  double scale = 1.0;  // 1 / J(baseline)
  Eigen::VectorXd last_x;
  TuningEvaluationResult last;
  bool last_has_gradient = false;

  const TuningEvaluationResult& at(const double* x, int n, bool need_gradient) {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (last_x.size() == n && last_x == xv && (last_has_gradient || !need_gradient)) return last;
    last = need_gradient ? objective->evaluate_with_gradient(xv) : objective->evaluate(xv);
    last_x = xv;
    last_has_gradient = need_gradient;
    return last;
  }
};

double objective_callback(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const TuningEvaluationResult& r = c->at(x, static_cast<int>(n), grad != nullptr);
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[j] = r.gradient(j) * c->scale;
    return r.value * c->scale;
  } catch (const TuningStopped&) {
    c->stopped = true;
    c->opt->force_stop();
    return HUGE_VAL;
  }
}

// m constraints: peak|u_i| / τmax_i − 1 ≤ 0.
void constraint_callback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const TuningEvaluationResult& r = c->at(x, static_cast<int>(n), grad != nullptr);
    for (unsigned i = 0; i < m; ++i) {
      result[i] = r.peak_command_ratio(i) - 1.0;
      if (grad)
        for (unsigned j = 0; j < n; ++j) grad[i * n + j] = r.peak_command_gradient(i, j);
    }
  } catch (const TuningStopped&) {
    c->stopped = true;
    c->opt->force_stop();
    for (unsigned i = 0; i < m; ++i) result[i] = HUGE_VAL;
  }
}

TuningResult NloptOptimizer::minimize(TuningObjective& objective, const TuningSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  objective.reset();
  const GainSpace& space = objective.space();
  const int n = space.size();
  const bool constrained = settings.constraints && supports_constraints();
  objective.set_penalty(!constrained);
  nlopt::opt opt(algorithm_of(name_), static_cast<unsigned>(n));
  nlopt::srand(settings.seed);
  Context ctx;
  ctx.objective = &objective;
  ctx.opt = &opt;
  ctx.gradient = uses_gradient();
  ctx.scale = 1.0 / objective.baseline_cost();
  const Eigen::VectorXd lo = space.lower(), hi = space.upper();
  opt.set_lower_bounds(std::vector<double>(lo.data(), lo.data() + n));
  opt.set_upper_bounds(std::vector<double>(hi.data(), hi.data() + n));
  opt.set_min_objective(objective_callback, &ctx);
  if (constrained) opt.add_inequality_mconstraint(constraint_callback, &ctx, std::vector<double>(4, 1e-6));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_ftol_rel(settings.relative_tolerance);
  opt.set_xtol_rel(1e-6);
  if (name_.rfind("LN_", 0) == 0) {
    // A first step of a tenth of the box (in log10 units for log-scale gains).
    const Eigen::VectorXd step = 0.1 * (hi - lo);
    opt.set_initial_step(std::vector<double>(step.data(), step.data() + n));
  }
  Eigen::VectorXd x0 = settings.x0.size() == n ? settings.x0 : space.to_x(space.baseline());
  x0 = x0.cwiseMax(lo).cwiseMin(hi);
  std::vector<double> x(x0.data(), x0.data() + n);
  double f = 0.0;
  TuningResult result;
  result.optimizer = name_;
  try {
    const nlopt::result r = opt.optimize(x, f);
    result.status = nlopt_status(r);
  } catch (const nlopt::forced_stop&) {
    result.status = ctx.stopped ? TuningStatus::kInterrupted : TuningStatus::kForcedStop;
  } catch (const nlopt::roundoff_limited&) {
    result.status = TuningStatus::kRoundoffLimited;
    result.message = "NLopt: roundoff limited the progress (the result is still usable)";
  } catch (const std::exception& e) {
    result.status = TuningStatus::kFailure;
    result.message = std::string("NLopt: ") + e.what();
  }
  objective.set_penalty(true);
  finish_result(result, objective, std::chrono::duration<double>(
                                       std::chrono::steady_clock::now() - start).count());
  return result;
}

}  // namespace

std::unique_ptr<Optimizer> make_nlopt_optimizer(const std::string& algorithm) {
  algorithm_of(algorithm);  // validates the name
  return std::make_unique<NloptOptimizer>(algorithm);
}

}  // namespace robotune
