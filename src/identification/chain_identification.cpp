#include "robotune/identification/chain_identification.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/jet.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "identification/stop_on_request.hpp"
#include "robotune/identification/log_cholesky.hpp"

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

// The consistent fit's residuals: [A π(θ) − b], A = [R; √w diag(s)], b = [z; √w diag(s) π_prior],
// with one 10-entry block of log-Cholesky coordinates per link and one block of the 4 n drive
// parameters (π's entries 10 n … 14 n − 1 as they are). dπ_l/dθ_l comes from Jets.
class ConsistentResiduals final : public ceres::CostFunction {
 public:
  ConsistentResiduals(Eigen::MatrixXd A, Eigen::VectorXd b, int links, int extra)
      : A_(std::move(A)), b_(std::move(b)), n_(links), extra_(extra) {
    set_num_residuals(static_cast<int>(A_.rows()));
    for (int l = 0; l < n_; ++l) mutable_parameter_block_sizes()->push_back(10);
    mutable_parameter_block_sizes()->push_back(4 * n_);
    if (extra_ > 0) mutable_parameter_block_sizes()->push_back(extra_);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    using Jet = ceres::Jet<double, 10>;
    const int P = 14 * n_ + extra_;
    Eigen::VectorXd pi(P);
    std::vector<Eigen::Matrix<double, 10, 10>> dpi(static_cast<std::size_t>(n_));
    for (int l = 0; l < n_; ++l) {
      Jet theta[10];
      for (int k = 0; k < 10; ++k) theta[k] = Jet(parameters[l][k], k);
      const Eigen::Matrix<Jet, 10, 1> p = log_cholesky_to_parameters<Jet>(theta);
      for (int r = 0; r < 10; ++r) {
        pi(10 * l + r) = p(r).a;
        dpi[static_cast<std::size_t>(l)].row(r) = p(r).v.transpose();
      }
    }
    pi.segment(10 * n_, 4 * n_) = Eigen::Map<const Eigen::VectorXd>(parameters[n_], 4 * n_);
    if (extra_ > 0) pi.tail(extra_) = Eigen::Map<const Eigen::VectorXd>(parameters[n_ + 1], extra_);
    if (!pi.allFinite()) return false;  // exp overflowed: Ceres shortens the step
    Eigen::Map<Eigen::VectorXd>(residuals, A_.rows()) = A_ * pi - b_;
    if (jacobians == nullptr) return true;
    using RowBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    for (int l = 0; l < n_; ++l)
      if (jacobians[l] != nullptr)
        Eigen::Map<RowBlock>(jacobians[l], A_.rows(), 10) = A_.middleCols<10>(10 * l) * dpi[static_cast<std::size_t>(l)];
    if (jacobians[n_] != nullptr) Eigen::Map<RowBlock>(jacobians[n_], A_.rows(), 4 * n_) = A_.middleCols(10 * n_, 4 * n_);
    if (extra_ > 0 && jacobians[n_ + 1] != nullptr)
      Eigen::Map<RowBlock>(jacobians[n_ + 1], A_.rows(), extra_) = A_.rightCols(extra_);
    return true;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  int n_, extra_;
};

// √μ (θ − θ₀) on one link's log-Cholesky coordinates: the shape prior of the continuation in
// fit_consistent, whose weight μ (shared, changed between solves) goes to 0.
class ShapeAnchor final : public ceres::SizedCostFunction<10, 10> {
 public:
  ShapeAnchor(const Eigen::Matrix<double, 10, 1>& theta0, const double* root_mu) : theta0_(theta0), root_mu_(root_mu) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Matrix<double, 10, 1>> theta(parameters[0]);
    Eigen::Map<Eigen::Matrix<double, 10, 1>> r(residuals);
    r = *root_mu_ * (theta - theta0_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 10, 10, Eigen::RowMajor>> J(jacobians[0]);
      J = *root_mu_ * Eigen::Matrix<double, 10, 10>::Identity();
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 10, 1> theta0_;
  const double* root_mu_;
};

}  // namespace

RowCompressor::RowCompressor(int columns)
    : M_(Eigen::MatrixXd::Zero(columns + 1 + 1024, columns + 1)), fill_(columns + 1), columns_(columns) {}

void RowCompressor::reduce() {
  const Eigen::Index top = columns_ + 1;
  if (fill_ == top) return;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M_.topRows(fill_));
  const Eigen::MatrixXd T = qr.matrixQR().topRows(top).triangularView<Eigen::Upper>();
  M_.setZero();
  M_.topRows(top) = T;
  fill_ = top;
}

void RowCompressor::add(const double* row, double y) {
  M_.row(fill_).head(columns_) = Eigen::Map<const Eigen::RowVectorXd>(row, columns_);
  M_(fill_, columns_) = y;
  ++rows_;
  if (++fill_ == M_.rows()) reduce();
}

void RowCompressor::finish(Eigen::MatrixXd& R, Eigen::VectorXd& z, double& rest_sq) {
  reduce();
  R = M_.topLeftCorner(columns_, columns_);
  z = M_.col(columns_).head(columns_);
  rest_sq = M_(columns_, columns_) * M_(columns_, columns_);
}

void require_offset_separable(const std::vector<std::string>& joints, const std::vector<double>& widths,
                              const std::vector<int>& within, int samples) {
  const int share = static_cast<int>(std::ceil(kOffsetSeparatingShare * samples)), needed = std::max(20, share);
  for (std::size_t j = 0; j < widths.size(); ++j) {
    if (within[j] >= needed) continue;
    std::ostringstream s;
    s << "identification.friction = offset: joint '" << joints[j] << "' has " << within[j] << " of " << samples
      << " samples with |qd| within its Coulomb width " << widths[j] << " rad/s or m/s (limit: " << needed
      << ", " << 100 * kOffsetSeparatingShare << " % of them" << (needed == share ? "" : " but at least 20")
      << "), too few to tell its torque offset from F_c+ - F_c- (they differ only there); give robot.drives."
      << joints[j] << ".coulomb_width (or coulomb_width in its DH table's friction; a measured sigmoid's 2/phi2), or "
         "fit friction: coulomb (a symmetric F_c and an offset)";
    throw Error(s.str());
  }
}

std::vector<int> nonphysical_links(const Eigen::VectorXd& pi, int links) {
  std::vector<int> out;
  for (int l = 0; l < links; ++l)
    if (!physical_link(pi.segment<10>(10 * l))) out.push_back(l);
  return out;
}

bool drives_nonnegative(const Eigen::VectorXd& pi, int links) {
  const Eigen::VectorXd d = pi.tail(4 * links);
  return d.allFinite() && (d.array() >= -1e-12 * (1.0 + d.cwiseAbs().maxCoeff())).all();
}

ConsistentFit fit_consistent(const Eigen::MatrixXd& R_in, const Eigen::VectorXd& z, double rest_sq, Eigen::Index rows,
                             int links, const Eigen::VectorXd& start, const Eigen::VectorXd& prior,
                             double prior_weight, const std::vector<bool>& zero_drives, int extra,
                             bool symmetric_coulomb) {
  const int P = 14 * links + extra;
  if (extra < 0 || R_in.rows() != P || R_in.cols() != P || z.size() != P || start.size() != P || prior.size() != P)
    throw Error("fit_consistent: the compressed regressor, start and prior must have 14 n + extra = " +
                std::to_string(P) + " entries");
  if (!zero_drives.empty() && zero_drives.size() != static_cast<std::size_t>(4 * links))
    throw Error("fit_consistent: zero_drives has " + std::to_string(zero_drives.size()) + " flags, 4 n = " +
                std::to_string(4 * links) + " expected");
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight))
    throw Error("identification.prior_weight = " + number(prior_weight) + ": must be finite and >= 0");
  // A drive parameter held at 0 has no column: nothing moves it, the prior keeps it at 0.
  Eigen::MatrixXd R = R_in;
  for (std::size_t k = 0; k < zero_drives.size(); ++k)
    if (zero_drives[k]) R.col(10 * links + static_cast<Eigen::Index>(k)).setZero();
  // A symmetric Coulomb coefficient F_c+ = F_c−: the F_c+ entry carries both columns.
  if (symmetric_coulomb)
    for (int i = 0; i < links; ++i) {
      R.col(12 * links + i) += R.col(13 * links + i);
      R.col(13 * links + i).setZero();
    }
  Eigen::VectorXd s = R.colwise().norm().transpose();
  double mean = 0.0;
  int excited = 0;
  for (int c = 0; c < P; ++c)
    if (s(c) > 0.0) {
      mean += s(c);
      ++excited;
    }
  if (excited == 0) throw NumericalFailure("identification: the data excite no parameter");
  mean /= excited;
  for (int c = 0; c < P; ++c)
    if (!(s(c) > 1e-12 * mean)) s(c) = mean;
  // The prior acts where the data say nothing: on the null space of the column-scaled
  // regressor R S⁻¹ (eigenvalues of its Gram matrix below kNullSpace of the largest), in the
  // scaled coordinates S π, so that it pins the combinations no data can see and leaves
  // what the data determine to them.
  const Eigen::MatrixXd Rs = R * s.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(Rs.transpose() * Rs);
  constexpr double kNullSpace = 1e-10;
  const double top = gram.eigenvalues().maxCoeff();
  int null_dim = 0;
  while (null_dim < P && gram.eigenvalues()(null_dim) < kNullSpace * top) ++null_dim;
  const Eigen::MatrixXd Nt = gram.eigenvectors().leftCols(null_dim).transpose() * s.asDiagonal();  // N̂ᵀ S
  const double root_w = std::sqrt(prior_weight);
  const Eigen::Index prior_rows = prior_weight > 0.0 ? null_dim : 0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P + prior_rows, P);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(P + prior_rows);
  A.topRows(P) = R;
  b.head(P) = z;
  if (prior_rows > 0) {
    A.bottomRows(prior_rows) = root_w * Nt;
    b.tail(prior_rows) = root_w * (Nt * prior);
  }

  std::vector<Eigen::Matrix<double, 10, 1>> theta(static_cast<std::size_t>(links));
  for (int l = 0; l < links; ++l) theta[static_cast<std::size_t>(l)] = parameters_to_log_cholesky(start.segment<10>(10 * l));
  Eigen::VectorXd drives = start.segment(10 * links, 4 * links).cwiseMax(0.0);
  Eigen::VectorXd more = start.tail(extra);
  for (std::size_t k = 0; k < zero_drives.size(); ++k)
    if (zero_drives[k]) drives(static_cast<Eigen::Index>(k)) = 0.0;
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (auto& t : theta) blocks.push_back(t.data());
  blocks.push_back(drives.data());
  if (extra > 0) blocks.push_back(more.data());
  problem.AddResidualBlock(new ConsistentResiduals(A, b, links, extra), nullptr, blocks);
  for (int k = 0; k < 4 * links; ++k) problem.SetParameterLowerBound(drives.data(), k, 0.0);
  double root_mu = 0.0;
  for (auto& t : theta) problem.AddResidualBlock(new ShapeAnchor(t, &root_mu), nullptr, t.data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  // Gauss–Newton steps from the start (a wide trust region): with the default radius the
  // first steps are so damped that 3000 iterations from the nominal UR5 did not converge
  // (weighted residual RMS 1.5 against the linear fit's 1.003); with 1e14, 127 iterations
  // reach 1.004.
  options.initial_trust_region_radius = 1e14;
  options.max_num_iterations = 1000;
  options.function_tolerance = 1e-11;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.logging_type = ceres::SILENT;
  identification_detail::StopOnRequest stop;
  options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  // Continuation on a shape anchor √μ (θ − θ₀): with μ = 0 from the start, Levenberg–Marquardt
  // drove a UR5 wrist link towards a degenerate body (where exp(·) flattens the coordinates)
  // and stopped at a weighted residual RMS of 1.00435 against the linear fit's 1.00274, with
  // base parameters 9 standard deviations off; releasing the anchor in steps (μ / rows = 1,
  // 1e-2, 1e-4, 1e-6, 0, each solve warm-started) reached 1.0028 and 2 standard deviations.
  double first_cost = 0.0;
  int iterations = 0;
  const double scale = static_cast<double>(std::max<Eigen::Index>(1, rows));
  const double mus[] = {1.0, 1e-2, 1e-4, 1e-6, 0.0};
  for (std::size_t k = 0; k < std::size(mus); ++k) {
    root_mu = std::sqrt(mus[k] * scale);
    ceres::Solve(options, &problem, &summary);
    identification_detail::throw_if_stopped(summary, "identification (the physically consistent fit)");
    if (k == 0) first_cost = summary.initial_cost;
    iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) break;
  }
  summary.initial_cost = first_cost;
  ConsistentFit fit;
  fit.solver_report = summary.BriefReport();
  // At the cap the estimate still creeps along directions the data barely see (a UR5 wrist
  // link: 1000 iterations end 1.4e-4 of the cost above where 7377 end, the validation RMS
  // equal to 6 digits): the report says how flat the cost had become.
  const auto& its = summary.iterations;
  if (summary.termination_type == ceres::NO_CONVERGENCE && its.size() > 100) {
    const double before = its[its.size() - 101].cost, last = its.back().cost;
    std::ostringstream s;
    s.precision(3);
    s << " (the iteration cap " << options.max_num_iterations << "; over its last 100 iterations the cost fell by "
      << (before - last) / std::max(last, std::numeric_limits<double>::min()) << " of itself)";
    fit.solver_report += s.str();
  }
  fit.iterations = iterations;
  fit.initial_cost = summary.initial_cost;
  fit.final_cost = summary.final_cost;
  fit.parameters.resize(P);
  for (int l = 0; l < links; ++l)
    fit.parameters.segment<10>(10 * l) = log_cholesky_to_parameters<double>(theta[static_cast<std::size_t>(l)].data());
  fit.parameters.segment(10 * links, 4 * links) = drives;
  if (symmetric_coulomb) fit.parameters.segment(13 * links, links) = drives.segment(2 * links, links);
  if (extra > 0) fit.parameters.tail(extra) = more;
  if (!summary.IsSolutionUsable() || !fit.parameters.allFinite())
    throw NumericalFailure("identification: the physically consistent fit failed: " + summary.BriefReport());
  fit.nonphysical_links = nonphysical_links(fit.parameters.head(14 * links), links);
  const double res_sq = (R_in * fit.parameters - z).squaredNorm() + rest_sq;
  fit.residual_rms = std::sqrt(res_sq / static_cast<double>(std::max<Eigen::Index>(1, rows)));
  return fit;
}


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

double acceleration_noise_gain(double cutoff, double h) {
  // White noise of unit variance through the bilinear Butterworth run forward and backward,
  // |H(ω)|⁴ = 1 / (1 + (tan(ω/2) / tan(ω₀/2))⁴)², and the second difference, |D(ω)|² =
  // (4 sin²(ω/2) / h²)²: var = (1/π) ∫₀^π |H|⁴ |D|² dω (midpoint rule; the trimmed ends
  // leave the stationary part).
  const double w0 = 2.0 * kPi * std::min(cutoff, 0.45 / h) * h, t0 = std::tan(0.5 * w0);
  constexpr int kPoints = 20000;
  double sum = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    const double w = kPi * (k + 0.5) / kPoints, r = std::pow(std::tan(0.5 * w) / t0, 4);
    const double s2 = std::sin(0.5 * w) * std::sin(0.5 * w), d = 4.0 * s2 / (h * h);
    sum += d * d / ((1.0 + r) * (1.0 + r));
  }
  return std::sqrt(sum / kPoints);
}

double generated_data_cutoff(double bandwidth, double h, const Eigen::VectorXd& sigma_q, const Eigen::VectorXd& sigma_tau,
                             const Eigen::MatrixXd& inertia) {
  const double lo = cutoff_for_bandwidth(bandwidth, h), hi = 0.2 / h;
  auto fits = [&](double cutoff) {
    const double gain = acceleration_noise_gain(cutoff, h);
    for (Eigen::Index j = 0; j < inertia.rows(); ++j) {
      // Without torque noise any added noise is too much: such a joint takes the lower end.
      const double added = inertia.row(j).cwiseProduct(sigma_q.transpose()).norm() * gain;
      if (added > kFilterNoiseShare * sigma_tau(j)) return false;
    }
    return true;
  };
  if (lo >= hi || !fits(lo)) return lo;
  if (fits(hi)) return hi;
  double a = lo, b = hi;  // fits(a), !fits(b)
  for (int it = 0; it < 30 && b - a > 1e-3 * a; ++it) {
    const double mid = std::sqrt(a * b);
    (fits(mid) ? a : b) = mid;
  }
  return a;
}

void check_settings(const ChainIdentificationSettings& s) {
  require_positive(s.step, "simulation.step", " s");
  require_positive(s.period, "identification.period", " s");
  require_positive(s.duration, "identification.duration", " s");
  require_positive(s.validation_duration, "identification.validation_duration", " s");
  if (!(s.filter_cutoff >= 0.0) || !std::isfinite(s.filter_cutoff))  // 0: chosen (identify_chain)
    throw Error("identification.filter_cutoff = " + number(s.filter_cutoff) +
                " Hz: must be finite and >= 0 (0 or not given: chosen from the excitation and the noise)");
  if (s.filter_cutoff >= 0.45 / s.step)
    throw Error("identification.filter_cutoff = " + number(s.filter_cutoff) + " Hz: at or above 0.45 of the log's rate " +
                number(1.0 / s.step) + " Hz (simulation.step = " + number(s.step) + " s)");
  if (!(s.prior_weight >= 0.0) || !std::isfinite(s.prior_weight))
    throw Error("identification.prior_weight = " + number(s.prior_weight) + ": must be finite and >= 0");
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
    throw UnexcitedParameters("identification: the data do not excite every base parameter (rank " +
                                  std::to_string(fit.rank) + " of " + std::to_string(P) +
                                  "): a longer period, more harmonics or a wider range_fraction may help",
                              fit.rank, P);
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
  identification_detail::StopOnRequest stop;
  options.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  identification_detail::throw_if_stopped(summary, "identification (the base-parameter fit)");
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

FrictionColumns friction_columns(const BaseParameterSet& base, int n, FrictionFit friction) {
  const int P = base.rank;
  FrictionColumns out;
  if (friction == FrictionFit::kModel || friction == FrictionFit::kOffset) {
    out.T = Eigen::MatrixXd::Identity(P, P);
    out.offsets = friction == FrictionFit::kOffset;
    return out;
  }
  // The base parameter of each Coulomb entry of π (12 n + i: F_c+ of joint i, 13 n + i: F_c−).
  std::vector<int> plus(static_cast<std::size_t>(n), -1), minus(static_cast<std::size_t>(n), -1);
  for (int c = 0; c < P; ++c) {
    const int col = base.columns[static_cast<std::size_t>(c)];
    if (col < 12 * n) continue;
    const Eigen::RowVectorXd row = base.full_to_base.row(c);
    if (std::abs(row(col) - 1.0) > 1e-9 || (row.array().abs() > 1e-9).count() != 1)
      throw Error("identification.friction = " + std::string(choice_name(friction)) + ": base parameter " +
                  base.names[static_cast<std::size_t>(c)] + " combines a Coulomb coefficient with others");
    (col < 13 * n ? plus : minus)[static_cast<std::size_t>(col % n)] = c;
  }
  std::vector<int> theta_of(static_cast<std::size_t>(P), -1);
  int q = 0;
  for (int c = 0; c < P; ++c) {
    const bool coulomb = base.columns[static_cast<std::size_t>(c)] >= 12 * n;
    if (!coulomb) theta_of[static_cast<std::size_t>(c)] = q++;
  }
  if (friction == FrictionFit::kCoulomb) {
    out.offsets = true;
    for (int i = 0; i < n; ++i) {
      const int a = plus[static_cast<std::size_t>(i)], b = minus[static_cast<std::size_t>(i)];
      if (a < 0 && b < 0) continue;
      if (a >= 0) theta_of[static_cast<std::size_t>(a)] = q;
      if (b >= 0) theta_of[static_cast<std::size_t>(b)] = q;
      ++q;
    }
  }
  out.T = Eigen::MatrixXd::Zero(P, q);
  for (int c = 0; c < P; ++c)
    if (theta_of[static_cast<std::size_t>(c)] >= 0) out.T(c, theta_of[static_cast<std::size_t>(c)]) = 1.0;
  return out;
}

}  // namespace robotune
