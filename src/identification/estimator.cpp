#include "robotune/types.hpp"
#include "robotune/identification/estimator.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "identification/stop_on_request.hpp"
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
    throw Error("identification: " + std::to_string(data.size()) + " samples, too few for " +
                std::to_string(P) + " base parameters (at least " + std::to_string((2 * P + 3) / 4) +
                " are needed)");
}

// The weighted least-squares problem ‖W π − y‖² compressed to its triangular factor:
// [W y] = Q [R z; 0 ρ], so ‖W π − y‖² = ‖R π − z‖² + ρ². It is built by streaming blocks of
// rows through Householder QR, so its memory does not grow with the number of samples.
struct CompressedProblem {
  Matrix<double, P, P> R = Matrix<double, P, P>::Zero();
  Vector<double, P> z = Vector<double, P>::Zero();
  double rest_sq = 0.0;  // ρ², the part of ‖y‖² no π can explain
  Eigen::Index rows = 0;  // rows of W (4 per sample)

  double residual_sq(const Vector<double, P>& pi) const { return (R * pi - z).squaredNorm() + rest_sq; }
};

CompressedProblem compress(const Model& m, const IdentificationData& d, const Vector<double, 4>& sigma) {
  constexpr int kBlockSamples = 256;
  constexpr int kTop = P + 1;
  // Rows 0..P of `M` hold the current triangular factor of [W y]; the rest a block of new rows.
  Eigen::Matrix<double, Eigen::Dynamic, P + 1> M(kTop + 4 * kBlockSamples, P + 1);
  M.setZero();
  Eigen::Index fill = kTop;
  CompressedProblem c;
  auto reduce = [&]() {
    if (fill == kTop) return;
    Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, P + 1>> qr(M.topRows(fill));
    const auto& QR = qr.matrixQR();
    M.setZero();
    M.topRows(kTop) = QR.topRows(kTop).template triangularView<Eigen::Upper>();
    fill = kTop;
  };
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Matrix<double, 4, P> Y = m.regressor(d.q[k], d.qd[k], d.qdd[k]);
    for (int j = 0; j < 4; ++j) {
      M.row(fill).template head<P>() = Y.row(j) / sigma(j);
      M(fill, P) = d.tau[k](j) / sigma(j);
      ++fill;
    }
    if (fill == M.rows()) reduce();
  }
  reduce();
  c.R = M.topLeftCorner(P, P);
  c.z = M.col(P).head(P);
  c.rest_sq = M(P, P) * M(P, P);
  c.rows = static_cast<Eigen::Index>(4 * d.size());
  return c;
}

// Condition number of W with unit-norm columns (so units do not dominate it). W and R have
// the same singular values and column norms, since W = Q R.
double scaled_condition(const Matrix<double, P, P>& R) {
  Matrix<double, P, P> Rs = R;
  for (Eigen::Index c = 0; c < Rs.cols(); ++c) {
    const double n = Rs.col(c).norm();
    if (n > 0) Rs.col(c) /= n;
  }
  // Dynamic size: GCC 12 warns falsely on the fixed-size JacobiSVD.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd{Rs});
  const auto& s = svd.singularValues();
  return s(s.size() - 1) > 0 ? s(0) / s(s.size() - 1) : INFINITY;
}

void finish(EstimationResult& r, const Model& kin, const CompressedProblem& c, bool bounds_hold) {
  const double res_sq = c.residual_sq(r.pi);
  const double dof = std::max<double>(1.0, static_cast<double>(c.rows - P));
  r.residual_rms = std::sqrt(res_sq / static_cast<double>(std::max<Eigen::Index>(1, c.rows)));
  if (r.std_dev.isZero()) {
    const double s2 = res_sq / dof;
    const Matrix<double, P, P> cov =
        (c.R.transpose() * c.R).ldlt().solve(Matrix<double, P, P>::Identity()) * s2;
    for (int i = 0; i < P; ++i) r.std_dev(i) = std::sqrt(std::max(0.0, cov(i, i)));
  }
  r.condition_number = scaled_condition(c.R);
  r.poorly_excited.clear();
  for (int i = 0; i < P; ++i)
    if (r.std_dev(i) > 0.1 * std::abs(r.pi(i))) r.poorly_excited.push_back(i);
  r.physically_consistent = bounds_hold && inertia_positive_definite(kin, r.pi);
}

EstimationResult solve_least_squares(const Model& kin, const CompressedProblem& c) {
  const Eigen::ColPivHouseholderQR<Matrix<double, P, P>> qr(c.R);
  EstimationResult r;
  r.method = "qr";
  r.success = qr.rank() == P;
  r.message = r.success ? "full rank" : "rank-deficient regressor (rank " +
                                            std::to_string(qr.rank()) + ")";
  r.pi = qr.solve(c.z);
  finish(r, kin, c, true);
  return r;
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
  EstimationResult r = solve_least_squares(kin, compress(kin, data, settings.torque_sigma));
  r.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

namespace {

// The whole data set without a robust loss: r = R π − z, which has the same minimiser,
// bounds included, as the per-sample residuals (they differ by the constant ρ²).
class CompressedResidual final : public ceres::SizedCostFunction<P, P> {
 public:
  explicit CompressedResidual(const CompressedProblem& c) : R_(c.R), z_(c.z) {}
  bool Evaluate(double const* const* params, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vector<double, P>> pi(params[0]);
    Eigen::Map<Vector<double, P>> r(residuals);
    r = R_ * pi - z_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, P, P, Eigen::RowMajor>> J(jacobians[0]);
      J = R_;
    }
    return true;
  }

 private:
  Matrix<double, P, P> R_;
  Vector<double, P> z_;
};

// One sample, for a robust loss: r = (Y π − τ) / σ with the analytic Jacobian Y / σ. Y is
// evaluated from the sample when Ceres asks, so no per-sample matrix is kept.
class SampleResidual final : public ceres::SizedCostFunction<4, P> {
 public:
  SampleResidual(const Model& m, const IdentificationData& d, std::size_t k,
                 const Vector<double, 4>& sigma)
      : m_(m), d_(d), k_(k), sigma_(sigma) {}
  bool Evaluate(double const* const* params, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vector<double, P>> pi(params[0]);
    Eigen::Map<Vector<double, 4>> r(residuals);
    const Matrix<double, 4, P> Y =
        sigma_.cwiseInverse().asDiagonal() * m_.regressor(d_.q[k_], d_.qd[k_], d_.qdd[k_]);
    r = Y * pi - d_.tau[k_].cwiseQuotient(sigma_);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 4, P, Eigen::RowMajor>> J(jacobians[0]);
      J = Y;
    }
    return true;
  }

 private:
  const Model& m_;
  const IdentificationData& d_;
  std::size_t k_;
  Vector<double, 4> sigma_;
};

}  // namespace

EstimationResult estimate_ceres(const Model& kin, const IdentificationData& data,
                                const EstimationSettings& settings) {
  require_derivatives(data);
  const auto start = Clock::now();
  const CompressedProblem compressed = compress(kin, data, settings.torque_sigma);
  // Start from the model's own (nominal) parameters, not from the least-squares solution,
  // so that Ceres has to solve the problem.
  Vector<double, P> pi = kin.parameters();
  ceres::Problem problem;
  ceres::Solver::Options options;
  if (settings.loss == RobustLoss::kNone) {
    problem.AddResidualBlock(new CompressedResidual(compressed), nullptr, pi.data());
    options.linear_solver_type = ceres::DENSE_QR;
  } else {
    for (std::size_t k = 0; k < data.size(); ++k) {
      ceres::LossFunction* loss = nullptr;
      if (settings.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(settings.loss_scale);
      else loss = new ceres::CauchyLoss(settings.loss_scale);
      problem.AddResidualBlock(new SampleResidual(kin, data, k, settings.torque_sigma), loss,
                               pi.data());
    }
    // One 13-parameter block: the normal equations are 13×13 whatever the data size.
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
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
  options.max_num_iterations = settings.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  identification_detail::StopOnRequest stop;
  options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  identification_detail::throw_if_stopped(summary, "identification (the Ceres fit)");

  EstimationResult r;
  r.method = "ceres";
  r.pi = pi;
  r.success = summary.IsSolutionUsable() && pi.allFinite();
  r.iterations = static_cast<int>(summary.iterations.size());
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.message = summary.BriefReport();
  if (settings.physically_consistent)
    for (int i = 0; i < P; ++i) bounds_hold = bounds_hold && pi(i) >= 0.0;
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{pi.data(), pi.data()}};
  if (covariance.Compute(blocks, &problem)) {
    Matrix<double, P, P> cov;
    covariance.GetCovarianceBlock(pi.data(), pi.data(), cov.data());
    // Ceres' covariance assumes unit-variance residuals: scale by the residual variance.
    const double dof = std::max<double>(1.0, static_cast<double>(compressed.rows - P));
    const double s2 = compressed.residual_sq(pi) / dof;
    for (int i = 0; i < P; ++i) r.std_dev(i) = std::sqrt(std::max(0.0, cov(i, i) * s2));
  }
  finish(r, kin, compressed, bounds_hold);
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
