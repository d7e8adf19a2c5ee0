#include "robotune/types.hpp"
#include "robotune/identification/estimator.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "robotune/error.hpp"

namespace robotune {
namespace {

using Model = ScaraModel<double>;
constexpr int P = Model::kNumBaseParameters;
using Clock = std::chrono::steady_clock;

void require_derivatives(const IdentificationData& data) {
  if (!data.has_derivatives)
    throw Error("identification: the data has no joint velocities and accelerations");
  if (data.size() * 4 < static_cast<std::size_t>(2 * P))
    throw Error("identification: too few samples for " + std::to_string(P) + " parameters");
}

// The stacked, row-weighted regressor W and torques y.
void stack(const Model& m, const IdentificationData& d, const Vector<double, 4>& sigma,
           Eigen::MatrixXd& W, Eigen::VectorXd& y) {
  const Eigen::Index n = static_cast<Eigen::Index>(d.size());
  W.resize(4 * n, P);
  y.resize(4 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Matrix<double, 4, P> Y = m.regressor(d.q[k], d.qd[k], d.qdd[k]);
    for (int j = 0; j < 4; ++j) {
      W.row(4 * k + j) = Y.row(j) / sigma(j);
      y(4 * k + j) = d.tau[k](j) / sigma(j);
    }
  }
}

// Condition number of W with unit-norm columns (so units do not dominate it).
double scaled_condition(const Eigen::MatrixXd& W) {
  Eigen::MatrixXd Ws = W;
  for (Eigen::Index c = 0; c < Ws.cols(); ++c) {
    const double n = Ws.col(c).norm();
    if (n > 0) Ws.col(c) /= n;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ws);
  const auto& s = svd.singularValues();
  return s(s.size() - 1) > 0 ? s(0) / s(s.size() - 1) : INFINITY;
}

void finish(EstimationResult& r, const Model& kin, const Eigen::MatrixXd& W,
            const Eigen::VectorXd& y, bool bounds_hold) {
  const Eigen::VectorXd res = W * r.pi - y;
  const double dof = std::max<double>(1.0, static_cast<double>(W.rows() - P));
  r.residual_rms = std::sqrt(res.squaredNorm() / static_cast<double>(W.rows()));
  if (r.std_dev.isZero()) {
    const double s2 = res.squaredNorm() / dof;
    const Eigen::MatrixXd cov =
        (W.transpose() * W).ldlt().solve(Eigen::MatrixXd::Identity(P, P)) * s2;
    for (int i = 0; i < P; ++i) r.std_dev(i) = std::sqrt(std::max(0.0, cov(i, i)));
  }
  r.condition_number = scaled_condition(W);
  r.poorly_excited.clear();
  for (int i = 0; i < P; ++i)
    if (r.std_dev(i) > 0.1 * std::abs(r.pi(i))) r.poorly_excited.push_back(i);
  r.physically_consistent = bounds_hold && inertia_positive_definite(kin, r.pi);
}

}  // namespace

std::string EstimationResult::brief_report() const {
  std::ostringstream s;
  s.precision(4);
  s << method << ": " << (success ? "converged" : "FAILED") << ", weighted residual RMS "
    << residual_rms << ", condition number " << condition_number << ", "
    << poorly_excited.size() << " poorly excited parameter(s)"
    << (physically_consistent ? ", physically consistent" : ", NOT physically consistent");
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

bool inertia_positive_definite(const Model& kin, const BaseVector& pi) {
  const Model m(kin.d0(), kin.a1(), kin.a2(), kin.gravity(), pi, kin.joint_limits());
  const auto& lim = kin.joint_limits();
  const double lo = std::isfinite(lim.lower[1]) ? lim.lower[1] : -kPi;
  const double hi = std::isfinite(lim.upper[1]) ? lim.upper[1] : kPi;
  for (int k = 0; k <= 64; ++k) {
    const double q2 = lo + (hi - lo) * k / 64.0;
    if (m.inertia_matrix(Vector<double, 4>(0, q2, 0, 0)).llt().info() != Eigen::Success)
      return false;
  }
  return true;
}

EstimationResult estimate_least_squares(const Model& kin, const IdentificationData& data,
                                        const EstimationSettings& settings) {
  require_derivatives(data);
  const auto start = Clock::now();
  Eigen::MatrixXd W;
  Eigen::VectorXd y;
  stack(kin, data, settings.torque_sigma, W, y);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  EstimationResult r;
  r.method = "qr";
  r.success = qr.rank() == P;
  r.message = r.success ? "full rank" : "rank-deficient regressor (rank " +
                                            std::to_string(qr.rank()) + ")";
  r.pi = qr.solve(y);
  finish(r, kin, W, y, true);
  r.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

namespace {

// One sample: r = (Y π − τ) / σ, with the analytic Jacobian Y / σ.
class RegressorResidual final : public ceres::SizedCostFunction<4, P> {
 public:
  RegressorResidual(const Matrix<double, 4, P>& Y, const Vector<double, 4>& tau)
      : Y_(Y), tau_(tau) {}
  bool Evaluate(double const* const* params, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vector<double, P>> pi(params[0]);
    Eigen::Map<Vector<double, 4>> r(residuals);
    r = Y_ * pi - tau_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 4, P, Eigen::RowMajor>> J(jacobians[0]);
      J = Y_;
    }
    return true;
  }

 private:
  Matrix<double, 4, P> Y_;
  Vector<double, 4> tau_;
};

}  // namespace

EstimationResult estimate_ceres(const Model& kin, const IdentificationData& data,
                                const EstimationSettings& settings) {
  require_derivatives(data);
  const auto start = Clock::now();
  // Start from the least-squares solution: the problem is linear, and a robust loss or
  // bounds then refine it.
  EstimationResult baseline = estimate_least_squares(kin, data, settings);
  Vector<double, P> pi = baseline.pi;
  ceres::Problem problem;
  for (std::size_t k = 0; k < data.size(); ++k) {
    Matrix<double, 4, P> Y = kin.regressor(data.q[k], data.qd[k], data.qdd[k]);
    Vector<double, 4> tau = data.tau[k];
    for (int j = 0; j < 4; ++j) {
      Y.row(j) /= settings.torque_sigma(j);
      tau(j) /= settings.torque_sigma(j);
    }
    ceres::LossFunction* loss = nullptr;
    if (settings.loss == "huber") loss = new ceres::HuberLoss(settings.loss_scale);
    else if (settings.loss == "cauchy") loss = new ceres::CauchyLoss(settings.loss_scale);
    else if (settings.loss != "none")
      throw Error("identification: unknown loss '" + settings.loss + "' (none, huber, cauchy)");
    problem.AddResidualBlock(new RegressorResidual(Y, tau), loss, pi.data());
  }
  bool bounds_hold = true;
  if (settings.physically_consistent) {
    // Every base parameter of the SCARA is a sum of masses, inertias, mass moments or
    // friction coefficients (with positive gear ratios), so none can be negative.
    for (int i = 0; i < P; ++i) {
      if (pi(i) < 0.0) pi(i) = 0.0;
      problem.SetParameterLowerBound(pi.data(), i, 0.0);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  EstimationResult r;
  r.method = "ceres";
  r.pi = pi;
  r.success = summary.IsSolutionUsable();
  r.iterations = static_cast<int>(summary.iterations.size());
  r.message = summary.BriefReport();
  if (settings.physically_consistent)
    for (int i = 0; i < P; ++i) bounds_hold = bounds_hold && pi(i) >= 0.0;
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{pi.data(), pi.data()}};
  Eigen::MatrixXd W;
  Eigen::VectorXd y;
  stack(kin, data, settings.torque_sigma, W, y);
  if (covariance.Compute(blocks, &problem)) {
    Matrix<double, P, P> cov;
    covariance.GetCovarianceBlock(pi.data(), pi.data(), cov.data());
    // Ceres' covariance assumes unit-variance residuals: scale by the residual variance.
    const double dof = std::max<double>(1.0, static_cast<double>(W.rows() - P));
    const double s2 = (W * pi - y).squaredNorm() / dof;
    for (int i = 0; i < P; ++i) r.std_dev(i) = std::sqrt(std::max(0.0, cov(i, i) * s2));
  }
  finish(r, kin, W, y, bounds_hold);
  r.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

Vector<double, 4> torque_prediction_rms(const Model& kin, const IdentificationData& data,
                                        const BaseVector& pi) {
  Vector<double, 4> sum = Vector<double, 4>::Zero();
  for (std::size_t k = 0; k < data.size(); ++k) {
    const Vector<double, 4> r = kin.regressor(data.q[k], data.qd[k], data.qdd[k]) * pi - data.tau[k];
    sum += r.cwiseAbs2();
  }
  return (sum / static_cast<double>(std::max<std::size_t>(1, data.size()))).cwiseSqrt();
}

}  // namespace robotune
