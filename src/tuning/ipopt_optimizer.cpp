// Ipopt backend: interior point on J / J(baseline) over the gain box, with the exact
// gradient (ceres::Jet through the simulation), a limited-memory (L-BFGS) Hessian, and the
// peak-command limits as inequality constraints g_i = peak|u_i|/τmax_i − 1 ≤ 0 when asked.

#include <chrono>
#include <cmath>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include "robotune/error.hpp"
#include "robotune/tuning/optimizer.hpp"
#include "tuning/ipopt_box_minimizer.hpp"

namespace robotune {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class TuningNlp final : public Ipopt::TNLP {
 public:
  TuningNlp(TuningObjective& objective, const TuningSettings& settings, bool constrained)
      : objective_(objective), settings_(settings), constrained_(constrained),
        scale_(1.0 / objective.baseline_cost()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = objective_.space().size();
    m = constrained_ ? 4 : 0;
    nnz_jac_g = m * n;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const Eigen::VectorXd lo = objective_.space().lower(), hi = objective_.space().upper();
    for (Index j = 0; j < n; ++j) {
      x_l[j] = lo(j);
      x_u[j] = hi(j);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = -1e19;  // Ipopt's −∞
      g_u[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    const GainSpace& space = objective_.space();
    Eigen::VectorXd x0 = settings_.x0.size() == n ? settings_.x0 : space.to_x(space.baseline());
    x0 = x0.cwiseMax(space.lower()).cwiseMin(space.upper());
    for (Index j = 0; j < n; ++j) x[j] = x0(j);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const TuningEvaluationResult* r = at(n, x, false);
    if (!r) return false;
    f = r->value * scale_;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const TuningEvaluationResult* r = at(n, x, true);
    if (!r) return false;
    for (Index j = 0; j < n; ++j) g[j] = r->gradient(j) * scale_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const TuningEvaluationResult* r = at(n, x, false);
    if (!r) return false;
    for (Index i = 0; i < m; ++i) g[i] = r->peak_command_ratio(i) - 1.0;
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col,
                  Number* values) override {
    if (!values) {
      for (Index i = 0, k = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j, ++k) {
          row[k] = i;
          col[k] = j;
        }
      return true;
    }
    const TuningEvaluationResult* r = at(n, x, true);
    if (!r) return false;
    for (Index i = 0, k = 0; i < m; ++i)
      for (Index j = 0; j < n; ++j, ++k) values[k] = r->peak_command_gradient(i, j);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // Stop at the simulation budget or on Ctrl-C (User_Requested_Stop).
    return !stopped_ && objective_.simulations() < settings_.max_evaluations;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}

  bool stopped() const { return stopped_; }

 private:
  // The evaluation at x, from the cache when x was just evaluated (with a gradient if asked).
  const TuningEvaluationResult* at(Index n, const Number* x, bool gradient) {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (last_x_.size() == n && last_x_ == xv && (!gradient || last_gradient_)) return &last_;
    if (stopped_) return nullptr;
    try {
      last_ = gradient ? objective_.evaluate_with_gradient(xv) : objective_.evaluate(xv);
    } catch (const TuningStopped&) {
      stopped_ = true;
      return nullptr;
    }
    last_x_ = xv;
    last_gradient_ = gradient;
    return &last_;
  }

  TuningObjective& objective_;
  const TuningSettings& settings_;
  bool constrained_;
  double scale_;
  bool stopped_ = false;
  Eigen::VectorXd last_x_;
  TuningEvaluationResult last_;
  bool last_gradient_ = false;
};

class IpoptOptimizer final : public Optimizer {
 public:
  std::string name() const override { return "ipopt"; }
  bool uses_gradient() const override { return true; }
  bool supports_constraints() const override { return true; }

  TuningResult minimize(TuningObjective& objective, const TuningSettings& settings) override {
    const auto start = std::chrono::steady_clock::now();
    objective.reset();
    objective.set_penalty(!settings.constraints);
    Ipopt::SmartPtr<TuningNlp> nlp = new TuningNlp(objective, settings, settings.constraints);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    set_tuning_options(*app, settings.relative_tolerance, settings.max_evaluations);
    TuningResult result;
    result.optimizer = "ipopt";
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      result.status = TuningStatus::kFailure;
      result.message = "Ipopt could not be initialized";
    } else {
      const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
      result.status = nlp->stopped() ? TuningStatus::kInterrupted : ipopt_status(static_cast<int>(s));
      if (result.status == TuningStatus::kFailure || s < 0)
        result.message = "Ipopt returned status " + std::to_string(static_cast<int>(s));
    }
    objective.set_penalty(true);
    finish_result(result, objective, std::chrono::duration<double>(
                                         std::chrono::steady_clock::now() - start).count());
    return result;
  }
};

}  // namespace

std::unique_ptr<Optimizer> make_ipopt_optimizer() { return std::make_unique<IpoptOptimizer>(); }

}  // namespace robotune
