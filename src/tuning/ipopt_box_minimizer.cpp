// Ipopt on a box with the objective's exact gradient (tuning/box_minimizer.hpp's "ipopt"):
// the gradient-based tuning of a robot file's problem. Unconstrained but for the bounds (the
// peak-command limits are in the cost as a penalty), limited-memory Hessian.

#include "tuning/ipopt_box_minimizer.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include "robotune/io/interrupt.hpp"

namespace robotune {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class BoxNlp final : public Ipopt::TNLP {
 public:
  BoxNlp(const BoxGradientObjective& f, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
         const Eigen::VectorXd& x0, int budget)
      : f_(f), lower_(lower), upper_(upper), x0_(x0), budget_(budget) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(x0_.size());
    m = nnz_jac_g = nnz_h_lag = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = lower_(j);
      x_u[j] = upper_(j);
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index j = 0; j < n; ++j) x[j] = std::min(std::max(x0_(j), lower_(j)), upper_(j));
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    if (!at(n, x, false)) return false;
    f = value_;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    if (!at(n, x, true)) return false;
    for (Index j = 0; j < n; ++j) g[j] = gradient_(j);
    return gradient_.allFinite();
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    return !interrupted_ && calls_ < budget_;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}

  const std::exception_ptr& interrupted() const { return interrupted_; }
  int calls() const { return calls_; }

 private:
  // f (and its gradient if asked) at x, from the last call when x is the same point: Ipopt
  // asks for the value and the gradient of one point separately.
  bool at(Index n, const Number* x, bool gradient) {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (last_x_.size() == n && last_x_ == xv && (!gradient || has_gradient_)) return true;
    if (interrupted_ || calls_ >= budget_) return false;
    try {
      ++calls_;
      gradient_ = Eigen::VectorXd::Zero(n);
      value_ = f_(xv, gradient ? &gradient_ : nullptr);
    } catch (...) {  // Interrupted or another error: rethrown once Ipopt has stopped
      interrupted_ = std::current_exception();
      return false;
    }
    last_x_ = xv;
    has_gradient_ = gradient;
    return true;
  }

  const BoxGradientObjective& f_;
  Eigen::VectorXd lower_, upper_, x0_;
  int budget_ = 0, calls_ = 0;
  std::exception_ptr interrupted_;
  Eigen::VectorXd last_x_, gradient_;
  double value_ = 0.0;
  bool has_gradient_ = false;
};

}  // namespace

TuningStatus ipopt_status(int status) {
  switch (static_cast<Ipopt::ApplicationReturnStatus>(status)) {
    case Ipopt::Solve_Succeeded: return TuningStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level: return TuningStatus::kAcceptable;
    case Ipopt::User_Requested_Stop: return TuningStatus::kMaxEvaluations;
    case Ipopt::Maximum_Iterations_Exceeded: return TuningStatus::kMaxIterations;
    case Ipopt::Search_Direction_Becomes_Too_Small: return TuningStatus::kConverged;
    case Ipopt::Infeasible_Problem_Detected: return TuningStatus::kInfeasible;
    case Ipopt::Restoration_Failed: return TuningStatus::kRestorationFailed;
    case Ipopt::Error_In_Step_Computation: return TuningStatus::kStepError;
    case Ipopt::Invalid_Number_Detected: return TuningStatus::kInvalidNumber;
    default: return TuningStatus::kFailure;
  }
}

void set_tuning_options(Ipopt::IpoptApplication& app, double relative_tolerance, int max_iterations) {
  app.Options()->SetIntegerValue("print_level", 0);
  app.Options()->SetStringValue("sb", "yes");
  app.Options()->SetStringValue("hessian_approximation", "limited-memory");
  app.Options()->SetStringValue("mu_strategy", "adaptive");
  app.Options()->SetNumericValue("tol", relative_tolerance);
  app.Options()->SetNumericValue("acceptable_tol", 1e-4);
  app.Options()->SetIntegerValue("max_iter", std::max(1, max_iterations));
}

BoxMinimizerResult minimize_in_box_ipopt(const BoxGradientObjective& f, const Eigen::VectorXd& lower,
                                         const Eigen::VectorXd& upper, const Eigen::VectorXd& x0,
                                         const BoxMinimizerSettings& settings) {
  Ipopt::SmartPtr<BoxNlp> nlp = new BoxNlp(f, lower, upper, x0, settings.max_evaluations);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  set_tuning_options(*app, settings.relative_tolerance, settings.max_evaluations);
  BoxMinimizerResult result;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = TuningStatus::kFailure;
    result.message = "Ipopt could not be initialized";
    result.failed = true;
    return result;
  }
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
  if (nlp->interrupted()) std::rethrow_exception(nlp->interrupted());
  // The words of the SCARA's Ipopt backend (User_Requested_Stop: the budget).
  result.status = ipopt_status(static_cast<int>(s));
  result.failed = tuning_failed(result.status);
  if (result.status == TuningStatus::kFailure) result.message = "Ipopt returned status " + std::to_string(static_cast<int>(s));
  return result;
}

}  // namespace robotune
