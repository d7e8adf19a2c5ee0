#include "robotune/identification/chain_identification.hpp"

#include <memory>

#include <ceres/ceres.h>
#include <Eigen/SVD>

namespace robotune {
namespace chain_identification_detail {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require_positive(double v, const char* key, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw Error(std::string(key) + " = " + number(v) + unit + ": must be finite and > 0");
}

// One sample's N weighted equations W_k β = y_k; the Jacobian is W_k itself (row-major,
// what Ceres expects).
class SampleEquations final : public ceres::CostFunction {
 public:
  SampleEquations(const double* rows, const double* y, int n, int p) : rows_(rows), y_(y), n_(n), p_(p) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(p);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const RowMatrix> Wk(rows_, n_, p_);
    const Eigen::Map<const Eigen::VectorXd> beta(parameters[0], p_);
    Eigen::Map<Eigen::VectorXd>(residuals, n_) = Wk * beta - Eigen::Map<const Eigen::VectorXd>(y_, n_);
    if (jacobians != nullptr && jacobians[0] != nullptr) Eigen::Map<RowMatrix>(jacobians[0], n_, p_) = Wk;
    return true;
  }

 private:
  const double* rows_;
  const double* y_;
  int n_, p_;
};

}  // namespace

Eigen::VectorXd per_joint(const Eigen::VectorXd& given, int n, double fallback, const char* key) {
  if (given.size() == 0) return Eigen::VectorXd::Constant(n, fallback);
  if (given.size() != n)
    throw Error(std::string(key) + ": " + std::to_string(given.size()) + " values given, the chain has " +
                std::to_string(n) + " joints");
  for (int i = 0; i < n; ++i)
    if (!(given(i) >= 0.0) || !std::isfinite(given(i)))
      throw Error(std::string(key) + "[" + std::to_string(i) + "] = " + number(given(i)) +
                  ": a standard deviation must be finite and >= 0");
  return given;
}

void check_settings(const ChainIdentificationSettings& s) {
  require_positive(s.step, "simulation.step", " s");
  require_positive(s.period, "identification.period", " s");
  require_positive(s.duration, "identification.duration", " s");
  require_positive(s.validation_duration, "identification.validation_duration", " s");
  require_positive(s.filter_cutoff, "identification.filter_cutoff", " Hz");
  require_positive(s.loss_scale, "identification.loss_scale", "");
  require_positive(s.kp, "identification kp", " 1/s^2");
  require_positive(s.kd, "identification kd", " 1/s");
  if (s.harmonics < 1) throw Error("identification.harmonics = " + std::to_string(s.harmonics) + ": at least 1");
  if (!(s.range_fraction > 0.0 && s.range_fraction <= 1.0))
    throw Error("identification range_fraction = " + number(s.range_fraction) + ": must lie in (0, 1]");
  if (!(s.effort_fraction > 0.0 && s.effort_fraction <= 1.0))
    throw Error("identification effort_fraction = " + number(s.effort_fraction) + ": must lie in (0, 1]");
}

Fit fit_base_parameters(const RowMatrix& W, const Eigen::VectorXd& y, int rows_per_sample, RobustLoss loss,
                        double loss_scale) {
  const Eigen::Index rows = W.rows(), P = W.cols();
  const Eigen::VectorXd norms = W.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < P; ++c)
    if (!(norms(c) > 0.0) || !std::isfinite(norms(c)))
      throw NumericalFailure("identification: base parameter " + std::to_string(c) +
                             " has a zero or non-finite regressor column on the data: the motion does not excite it");
  // [W D⁻¹ y] = Q [R z; 0 ρ] by Householder QR over blocks of rows (D = diag of the column
  // norms), so that no second copy of W is made: ‖W β − y‖² = ‖R D β − z‖² + ρ².
  const Eigen::Index block = 1024, top = P + 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(top + block, P + 1);
  Eigen::Index fill = top;
  auto reduce = [&]() {
    if (fill == top) return;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M.topRows(fill));
    const Eigen::MatrixXd T = qr.matrixQR().topRows(top).triangularView<Eigen::Upper>();
    M.setZero();
    M.topRows(top) = T;
    fill = top;
  };
  for (Eigen::Index i = 0; i < rows; ++i) {
    M.row(fill).head(P) = W.row(i).cwiseQuotient(norms.transpose());
    M(fill, P) = y(i);
    if (++fill == M.rows()) reduce();
  }
  reduce();
  const Eigen::MatrixXd R = M.topLeftCorner(P, P);
  const Eigen::VectorXd z = M.col(P).head(P);

  Fit fit;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(R);
  fit.rank = static_cast<int>(qr.rank());
  if (fit.rank < P)
    throw NumericalFailure("identification: the data do not excite every base parameter (rank " +
                           std::to_string(fit.rank) + " of " + std::to_string(P) +
                           "): a longer period, more harmonics or a wider range_fraction may help");
  fit.baseline = Eigen::VectorXd(qr.solve(z)).cwiseQuotient(norms);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R);
  const Eigen::VectorXd sv = svd.singularValues();
  fit.condition_number = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;

  // Ceres from β = 0, one residual block per sample.
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(P);
  std::unique_ptr<ceres::LossFunction> loss_function;
  if (loss == RobustLoss::kHuber) loss_function = std::make_unique<ceres::HuberLoss>(loss_scale);
  else if (loss == RobustLoss::kCauchy) loss_function = std::make_unique<ceres::CauchyLoss>(loss_scale);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one loss shared by every block
  ceres::Problem problem(problem_options);
  for (Eigen::Index row = 0; row + rows_per_sample <= rows; row += rows_per_sample)
    problem.AddResidualBlock(new SampleEquations(W.data() + row * P, y.data() + row, rows_per_sample, static_cast<int>(P)),
                             loss_function.get(), beta.data());
  ceres::Solver::Options options;
  // P × P normal equations whatever the number of samples; each iteration refines the step
  // on the exact residual, so the answer reaches QR's accuracy.
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  // The problem is linear (quadratic without a robust loss): a wide initial trust region
  // makes the first steps Gauss–Newton steps instead of tiny damped ones.
  options.initial_trust_region_radius = 1e10;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-15;
  options.parameter_tolerance = 1e-13;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  fit.solver_report = summary.BriefReport();
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.initial_cost = summary.initial_cost;
  fit.final_cost = summary.final_cost;
  if (!summary.IsSolutionUsable() || !beta.allFinite())
    throw NumericalFailure("identification: Ceres failed: " + summary.BriefReport());
  fit.estimate = beta;

  // std dev: (WᵀW)⁻¹ σ̂² with (WᵀW)⁻¹ = D⁻¹ R⁻¹ R⁻ᵀ D⁻¹.
  const Eigen::VectorXd residual = W * beta - y;
  const double res_sq = residual.squaredNorm();
  fit.residual_rms = std::sqrt(res_sq / static_cast<double>(std::max<Eigen::Index>(1, rows)));
  const double s2 = res_sq / static_cast<double>(std::max<Eigen::Index>(1, rows - P));
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(P, P));
  fit.std_dev.resize(P);
  for (Eigen::Index i = 0; i < P; ++i) fit.std_dev(i) = std::sqrt(Rinv.row(i).squaredNorm() * s2) / norms(i);
  return fit;
}

}  // namespace chain_identification_detail
}  // namespace robotune
