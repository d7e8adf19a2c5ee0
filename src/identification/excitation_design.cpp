#include "robotune/identification/excitation_design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/data_log.hpp"
#include "robotune/io/atomic_file.hpp"
#include "robotune/io/csv.hpp"
#include "robotune/io/input_file.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/tuning/box_minimizer.hpp"
#include "robotune/types.hpp"

namespace robotune {
namespace {

using Chain = SerialChain<double>;

//! Points per period where the limits are checked (with the bound between them).
constexpr int kFineGrid = 1000;
//! The common amplitude factor keeps the torque below this share of the effort allowance on
//! the coarse grid (between its points the torque can rise a little; the final design is
//! checked on the fine grid).
constexpr double kEffortMargin = 0.97;
//! The share of the budget for the final LN_SBPLX polish of the best point, and the least
//! budget a run gets (fewer starts when the budget holds fewer).
constexpr double kPolishShare = 0.1;
constexpr int kLeastRunBudget = 200;
//! How far the optimizer may move each joint's centre from the centre of its range: this
//! share of the position allowance (the amplitude then has the rest).
constexpr double kCentreShift = 0.5;
//! The power of the smoothed condition number the runs minimize (see smoothed_condition_of).
constexpr double kSmoothingPower = 10.0;

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Limits {
  Eigen::VectorXd centre, half, velocity, acceleration, effort;  // allowances (infinite: none)
};

Limits limits_of(const Chain& nominal, const ExcitationDesignSettings& s) {
  const int n = nominal.dof();
  const auto& lim = nominal.joint_limits();
  Limits L;
  L.centre.resize(n);
  L.half.resize(n);
  L.velocity.resize(n);
  L.acceleration = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  L.effort.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::string& name = nominal.joint_names()[static_cast<std::size_t>(i)];
    const auto [a, b] = chain_identification_detail::excitation_range(lim, i, name);
    L.centre(i) = 0.5 * (a + b);
    L.half(i) = 0.5 * (b - a) * s.range_fraction;
    L.velocity(i) = s.range_fraction * lim.velocity[i];
    L.effort(i) = s.effort_fraction * lim.effort[i];
    if (s.acceleration_limit.size() == n) L.acceleration(i) = s.acceleration_limit(i);
  }
  return L;
}

void check(const Chain& nominal, const ExcitationDesignSettings& s) {
  if (s.harmonics < 2)
    throw Error("identification.harmonics = " + std::to_string(s.harmonics) +
                ": an excitation that starts and ends at rest needs at least 2 harmonics");
  if (!(s.period > 0.0) || !std::isfinite(s.period))
    throw Error("identification.period = " + number(s.period) + " s: must be finite and > 0");
  if (!(s.range_fraction > 0.0 && s.range_fraction <= 1.0))
    throw Error("identification range_fraction = " + number(s.range_fraction) + ": must lie in (0, 1]");
  if (!(s.effort_fraction > 0.0 && s.effort_fraction <= 1.0))
    throw Error("identification effort_fraction = " + number(s.effort_fraction) + ": must lie in (0, 1]");
  if (s.acceleration_limit.size() != 0 && s.acceleration_limit.size() != nominal.dof())
    throw Error("identification.acceleration_limit: " + std::to_string(s.acceleration_limit.size()) +
                " values, the robot has " + std::to_string(nominal.dof()) + " joints");
  for (Eigen::Index i = 0; i < s.acceleration_limit.size(); ++i)
    if (!(s.acceleration_limit(i) > 0.0))
      throw Error("identification.acceleration_limit[" + std::to_string(i) + "] = " + number(s.acceleration_limit(i)) +
                  ": must be > 0");
  if (s.grid < 10) throw Error("excitation design: a grid of " + std::to_string(s.grid) + " points is too coarse");
  if (s.max_evaluations < 1 || s.random_draws < 1 || s.starts < 1)
    throw Error("excitation design: at least one evaluation, one random draw and one start");
}

// The free variables: per joint i the harmonics l = 2..H (a_il then b_il, each x / l), then
// per joint its centre's shift from the range's centre (x · kCentreShift · the position
// allowance). a_i1 and b_i1 follow from the rest conditions. On the Panda problem the free
// centres and the smoothed runs lowered the optimized condition number from 23.1–25.8 to
// 18.9–23.9 (10000 evaluations, seeds 1, 2, 3, 4, 7, 11, 23, 31 and 5): at 4 s the velocity
// limit binds on every joint and the position limit on few, so a centre moves at little cost
// in amplitude.
Eigen::Index harmonic_variables(int n, int H) { return static_cast<Eigen::Index>(2 * (H - 1) * n); }
Eigen::Index free_variables(int n, int H) { return harmonic_variables(n, H) + n; }

FourierExcitationCoefficients from_free(const Eigen::VectorXd& x, int n, int H, double period, const Limits& L) {
  FourierExcitationCoefficients c;
  c.period = period;
  c.centre = L.centre;
  for (int i = 0; i < n; ++i) c.centre(i) += kCentreShift * L.half(i) * x(harmonic_variables(n, H) + i);
  c.sine = Eigen::MatrixXd::Zero(H, n);
  c.cosine = Eigen::MatrixXd::Zero(H, n);
  Eigen::Index k = 0;
  for (int i = 0; i < n; ++i)
    for (int l = 2; l <= H; ++l) {
      c.sine(l - 1, i) = x(k++) / l;
      c.cosine(l - 1, i) = x(k++) / l;
    }
  for (int i = 0; i < n; ++i) {
    double sa = 0.0, sb = 0.0;
    for (int l = 2; l <= H; ++l) {
      sa += l * c.sine(l - 1, i);
      sb += static_cast<double>(l * l) * c.cosine(l - 1, i);
    }
    c.sine(0, i) = -sa;    // q̇(0) = ω Σ l a_l = 0
    c.cosine(0, i) = -sb;  // q̈(0) = −ω² Σ l² b_l = 0
  }
  return c;
}

// The largest ratio |τ_i| / allowance_i of the nominal model on `points` points of a period.
double effort_ratio(const Chain& nominal, const FourierExcitationCoefficients& c, const Limits& L, int points,
                    Eigen::VectorXd* per_joint = nullptr) {
  const int n = c.joints();
  Eigen::VectorXd q(n), qd(n), qdd(n), worst = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < points; ++k) {
    c.evaluate(c.period * k / points, q, qd, qdd);
    const Eigen::VectorXd tau = nominal.inverse_dynamics<double>(q, qd, qdd);
    for (int i = 0; i < n; ++i)
      if (std::isfinite(L.effort(i))) worst(i) = std::max(worst(i), std::abs(tau(i)) / L.effort(i));
  }
  if (per_joint) *per_joint = worst;
  return worst.maxCoeff();
}

// c's motion shrunk towards rest at the range centres: its amplitudes and its centres'
// shifts times s.
FourierExcitationCoefficients scaled(FourierExcitationCoefficients c, double s, const Limits& L) {
  c.sine *= s;
  c.cosine *= s;
  c.centre = L.centre + s * (c.centre - L.centre);
  return c;
}

// Shares of the position, velocity and acceleration allowances on the fine grid, with the
// bound on what a peak adds between grid points (Δ²/8 times a bound of the next derivative).
// The position's is max(shift + up, down − shift): the swing above and below the joint's
// centre (up, down) and the centre's shift from the range's centre, in shares of the half
// allowance.
struct KinematicShares {
  Eigen::VectorXd position, velocity, acceleration, up, down, shift;
};

KinematicShares kinematic_shares(const FourierExcitationCoefficients& c, const Limits& L) {
  const int n = c.joints(), H = c.harmonics();
  const double w = 2.0 * kPi / c.period, dt = c.period / kFineGrid, between = dt * dt / 8.0;
  Eigen::VectorXd up = Eigen::VectorXd::Zero(n), down = up, pv = up, pa = up, b2 = up, b3 = up, b4 = up;
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int k = 0; k < kFineGrid; ++k) {
    c.evaluate(k * dt, q, qd, qdd);
    up = up.cwiseMax(q - c.centre);
    down = down.cwiseMax(c.centre - q);
    pv = pv.cwiseMax(qd.cwiseAbs());
    pa = pa.cwiseMax(qdd.cwiseAbs());
  }
  for (int l = 1; l <= H; ++l) {
    const double wl = w * l;
    const Eigen::VectorXd amp = (c.sine.row(l - 1).cwiseAbs2() + c.cosine.row(l - 1).cwiseAbs2()).cwiseSqrt().transpose();
    b2 += wl * wl * amp;
    b3 += wl * wl * wl * amp;
    b4 += wl * wl * wl * wl * amp;
  }
  KinematicShares s;
  s.up = (up + between * b2).cwiseQuotient(L.half);
  s.down = (down + between * b2).cwiseQuotient(L.half);
  s.shift = (c.centre - L.centre).cwiseQuotient(L.half);
  s.position = (s.shift + s.up).cwiseMax(s.down - s.shift);
  s.velocity.resize(n);
  s.acceleration.resize(n);
  for (int i = 0; i < n; ++i) {
    s.velocity(i) = std::isfinite(L.velocity(i)) ? (pv(i) + between * b3(i)) / L.velocity(i) : 0.0;
    s.acceleration(i) = std::isfinite(L.acceleration(i)) ? (pa(i) + between * b4(i)) / L.acceleration(i) : 0.0;
  }
  return s;
}

// Puts c inside the limits: each joint's amplitude scaled to its tightest kinematic
// allowance (the position's on either side of the shifted centre), then the whole motion
// shrunk towards the range centres (scaled) by the largest common factor (bisection on
// `points` points, margin kEffortMargin) that keeps the nominal torque inside the effort
// allowance.
FourierExcitationCoefficients inside_limits(const Chain& nominal, FourierExcitationCoefficients c, const Limits& L,
                                            int points, double margin) {
  const KinematicShares k = kinematic_shares(c, L);
  for (int i = 0; i < c.joints(); ++i) {
    double f = std::numeric_limits<double>::infinity();  // |shift| <= kCentreShift < 1
    if (k.up(i) > 0.0) f = std::min(f, (1.0 - k.shift(i)) / k.up(i));
    if (k.down(i) > 0.0) f = std::min(f, (1.0 + k.shift(i)) / k.down(i));
    if (k.velocity(i) > 0.0) f = std::min(f, 1.0 / k.velocity(i));
    if (k.acceleration(i) > 0.0) f = std::min(f, 1.0 / k.acceleration(i));
    if (!std::isfinite(f)) f = 0.0;  // the joint does not move
    c.sine.col(i) *= f;
    c.cosine.col(i) *= f;
  }
  if (effort_ratio(nominal, c, L, points) <= margin) return c;
  if (effort_ratio(nominal, scaled(c, 0.0, L), L, points) > margin) {
    Eigen::VectorXd per;
    effort_ratio(nominal, scaled(c, 0.0, L), L, points, &per);
    Eigen::Index j = 0;
    per.maxCoeff(&j);
    throw Error("excitation design: at rest at the centre of the joint ranges, joint " + std::to_string(j + 1) +
                " needs " + number(per(j)) + " of its effort allowance (effort_fraction · effort); raise "
                "identification effort_fraction or check the robot's effort limits");
  }
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 10; ++it) {
    const double mid = 0.5 * (lo + hi);
    (effort_ratio(nominal, scaled(c, mid, L), L, points) <= margin ? lo : hi) = mid;
  }
  return scaled(c, lo, L);
}

// The columns of the criterion: the fit's unknowns for a friction choice, W = [Y_b T, 1]
// (the identity block, the N offsets, with kCoulomb and kOffset), as the identification builds them.
struct CriterionColumns {
  const BaseParameterSet& base;
  FrictionColumns friction;
  bool all = true;  // T = 1 (kModel, kOffset): W's left block is Y_b itself
  CriterionColumns(const BaseParameterSet& b, int joints, FrictionFit fit)
      : base(b), friction(friction_columns(b, joints, fit)), all(fit == FrictionFit::kModel || fit == FrictionFit::kOffset) {}
  int count(int joints) const { return static_cast<int>(friction.T.cols()) + (friction.offsets ? joints : 0); }
};

// G = Σ Wᵀ W over the grid, normalized to unit diagonal: its eigenvalues.
Eigen::VectorXd information_eigenvalues(const Chain& nominal, const CriterionColumns& columns,
                                        const FourierExcitationCoefficients& x, int grid) {
  const BaseParameterSet& base = columns.base;
  const Eigen::MatrixXd& T = columns.friction.T;
  const int n = x.joints(), P = base.rank, Q = static_cast<int>(T.cols()), K = columns.count(n);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(K, K), Yb(n, P), W = Eigen::MatrixXd::Zero(n, K);
  if (columns.friction.offsets) W.rightCols(n).setIdentity();
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int k = 0; k < grid; ++k) {
    x.evaluate(x.period * k / grid, q, qd, qdd);
    const auto Y = nominal.regressor<double>(q, qd, qdd);
    for (int c = 0; c < P; ++c) Yb.col(c) = Y.col(base.columns[static_cast<std::size_t>(c)]);
    if (columns.all) W.leftCols(Q) = Yb;
    else W.leftCols(Q).noalias() = Yb * T;
    G.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose());
  }
  G = G.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd d = G.diagonal();
  for (int c = 0; c < K; ++c)
    if (!(d(c) > 0.0)) return Eigen::VectorXd::Zero(K);  // a column the motion does not excite
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Gn = s.asDiagonal() * G * s.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Gn, Eigen::EigenvaluesOnly).eigenvalues();
}

double condition_of(const Eigen::VectorXd& lambda) {
  const double lo = lambda.minCoeff(), hi = lambda.maxCoeff();
  return lo > 0.0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
}

// A smooth stand-in for the condition number that the optimizer's runs minimize: the
// eigenvalues' power means of order p and −p in place of the largest and the smallest
// (sqrt of their ratio; it rises to the condition number as p grows and is never above it).
// At the optimum several of the largest and of the smallest eigenvalues meet, where the
// condition number has a kink and the runs stall; the power means see all of them. On the
// Panda identification problem with the free centres (20000 evaluations, the seeds above)
// it lowered the optimum on 7 of the 9 seeds, on average from 20.96 to 19.90 (one equal, seed
// 5 rose from 19.51 to 22.32).
double smoothed_condition_of(const Eigen::VectorXd& lambda, double p) {
  if (!(lambda.minCoeff() > 0.0)) return std::numeric_limits<double>::infinity();
  const double top = lambda.maxCoeff(), bottom = lambda.minCoeff();  // scaled so that no power overflows
  const double hi = top * std::pow((lambda / top).array().pow(p).mean(), 1.0 / p);
  const double lo = bottom * std::pow((lambda / bottom).array().pow(-p).mean(), -1.0 / p);
  return std::sqrt(hi / lo);
}

// The optimizer's seed for run `run` of a design with `seed`: the two mixed (SplitMix64's
// finalizer), so that the runs of neighbouring seeds are not the same runs shifted by one
// (with seed + run, seeds 8, 9 and 10 ended at the same design).
unsigned run_seed(unsigned seed, int run) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + static_cast<std::uint64_t>(run) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<unsigned>((z ^ (z >> 31)) >> 32);
}

double log_det_of(const Eigen::VectorXd& lambda) {
  if (!(lambda.minCoeff() > 0.0)) return -std::numeric_limits<double>::infinity();
  return lambda.array().log().sum();
}

}  // namespace

std::string default_excitation_algorithm() {
  const std::vector<std::string> pagmo = pagmo_algorithms();
  return std::find(pagmo.begin(), pagmo.end(), "pagmo_cmaes") != pagmo.end() ? "pagmo_cmaes" : "LN_SBPLX";
}

void FourierExcitationCoefficients::evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                                             Eigen::VectorXd& qdd) const {
  const double w = 2.0 * kPi / period;
  q = centre;
  qd.setZero(centre.size());
  qdd.setZero(centre.size());
  for (int l = 1; l <= harmonics(); ++l) {
    const double wl = w * l, sn = std::sin(wl * t), cs = std::cos(wl * t);
    const auto a = sine.row(l - 1).transpose(), b = cosine.row(l - 1).transpose();
    q += a * sn + b * cs;
    qd += wl * (a * cs - b * sn);
    qdd -= wl * wl * (a * sn + b * cs);
  }
}

double excitation_criterion(const Chain& nominal, const BaseParameterSet& base, const FourierExcitationCoefficients& x,
                            int grid, ExcitationCriterion criterion, FrictionFit friction) {
  const Eigen::VectorXd lambda = information_eigenvalues(nominal, CriterionColumns(base, x.joints(), friction), x, grid);
  return criterion == ExcitationCriterion::kCond ? condition_of(lambda) : -log_det_of(lambda);
}

ExcitationDesign design_optimal_excitation(const Chain& nominal, const ExcitationDesignSettings& s,
                                           const std::function<void(int, double)>& progress) {
  check(nominal, s);
  const auto start = std::chrono::steady_clock::now();
  const int n = nominal.dof(), H = s.harmonics;
  const Limits L = limits_of(nominal, s);
  const BaseParameterSet base = compute_base_parameters(nominal);
  const CriterionColumns columns(base, n, s.friction);
  const Eigen::Index free = free_variables(n, H);
  // The value of a candidate: log10 of the condition number (its range spans decades), or
  // −log det; +inf-like for a candidate that excites a base parameter not at all. With
  // `smoothed`, the condition number's smooth stand-in.
  auto value_of_eigenvalues = [&](const Eigen::VectorXd& lambda, bool smoothed) {
    if (s.criterion == ExcitationCriterion::kCond) {
      const double k = smoothed ? smoothed_condition_of(lambda, kSmoothingPower) : condition_of(lambda);
      return std::isfinite(k) ? std::log10(k) : 300.0;
    }
    const double ld = log_det_of(lambda);
    return std::isfinite(ld) ? -ld : 1e300;
  };
  auto value_of = [&](const FourierExcitationCoefficients& c) {
    return value_of_eigenvalues(information_eigenvalues(nominal, columns, c, s.grid), false);
  };
  auto project = [&](const Eigen::VectorXd& x) {
    return inside_limits(nominal, from_free(x, n, H, s.period, L), L, s.grid, kEffortMargin);
  };

  ExcitationDesign d;
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<double, Eigen::VectorXd>> draws;  // value, point
  // The random draws are about the centres of the ranges (their centre variables 0).
  for (int r = 0; r < s.random_draws; ++r) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(free);
    for (Eigen::Index k = 0; k < harmonic_variables(n, H); ++k) x(k) = u(rng);
    const FourierExcitationCoefficients c = project(x);
    d.random_condition_numbers.push_back(condition_of(information_eigenvalues(nominal, columns, c, s.grid)));
    draws.emplace_back(value_of(c), x);
  }
  std::vector<double> sorted = d.random_condition_numbers;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t m = sorted.size();
  d.median_random_condition_number = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  // The starts: the best draws first (ties in draw order), then new random points.
  std::stable_sort(draws.begin(), draws.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Eigen::VectorXd best_x = draws.front().second;
  double best = draws.front().first;

  int evaluations = 0;
  bool smoothed = false;  // the runs before a polish minimize the smoothed condition number
  const BoxObjective f = [&](const Eigen::VectorXd& x) {
    throw_if_stop_requested("robotune excite (nothing was written)");  // Interrupted ends the search
    const Eigen::VectorXd lambda = information_eigenvalues(nominal, columns, project(x), s.grid);
    const double v = value_of_eigenvalues(lambda, false);
    ++evaluations;
    if (v < best) {  // the best point by the criterion itself
      best = v;
      best_x = x;
    }
    if (progress) progress(evaluations, best);
    return smoothed ? value_of_eigenvalues(lambda, true) : v;
  };
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(free, -1.0), upper = Eigen::VectorXd::Constant(free, 1.0);
  const std::vector<std::string> local = derivative_free_algorithms();
  const bool polish = s.algorithm != "LN_SBPLX" && s.max_evaluations >= 2 * kLeastRunBudget &&
                      std::find(local.begin(), local.end(), "LN_SBPLX") != local.end();
  const int polish_budget = polish ? static_cast<int>(kPolishShare * s.max_evaluations) : 0;
  const int run_budget_total = s.max_evaluations - polish_budget;
  d.starts = std::max(1, std::min(s.starts, run_budget_total / kLeastRunBudget));
  // A population method's least budget, checked here so that the error names excite's keys.
  if (s.algorithm.rfind("pagmo_", 0) == 0) {
    try {
      pagmo_population_size(s.algorithm, free, run_budget_total / d.starts);
    } catch (const Error& e) {
      throw Error("excite: identification.excite_evaluations (--max-evals) = " + std::to_string(s.max_evaluations) +
                  " is too small for " + s.algorithm + " from " + std::to_string(d.starts) + " start(s) (" + e.what() +
                  "); raise it, or choose --optimizer LN_SBPLX");
    }
  }
  BoxMinimizerResult result;
  smoothed = polish_budget > 0;
  for (int run = 0; run < d.starts; ++run) {
    Eigen::VectorXd x0(free);
    if (run < static_cast<int>(draws.size())) x0 = draws[static_cast<std::size_t>(run)].second;
    else
      for (Eigen::Index k = 0; k < free; ++k) x0(k) = u(rng);
    BoxMinimizerSettings bs;
    bs.algorithm = s.algorithm;
    // The runs share what the polish leaves: run r gets its part of what the earlier ones left.
    bs.max_evaluations = (run_budget_total - evaluations) / (d.starts - run);
    bs.seed = run_seed(s.seed, run);
    bs.relative_tolerance = 1e-8;
    result = minimize_in_box(f, lower, upper, x0, bs, "excite: ");
    if (result.failed) throw NumericalFailure("excite: the optimizer failed: " + result.message);
  }
  smoothed = false;
  if (polish_budget > 0) {
    BoxMinimizerSettings bs;
    bs.algorithm = "LN_SBPLX";
    bs.max_evaluations = s.max_evaluations - evaluations;
    bs.seed = s.seed;
    bs.relative_tolerance = 1e-10;
    const Eigen::VectorXd from = best_x;
    result = minimize_in_box(f, lower, upper, from, bs, "excite (polish): ");
    if (result.failed) throw NumericalFailure("excite: the polish failed: " + result.message);
  }
  d.evaluations = evaluations;
  d.status = choice_name(result.status);

  // The best point, checked for the torque on the fine grid (shrunk further if needed).
  FourierExcitationCoefficients c = project(best_x);
  if (effort_ratio(nominal, c, L, kFineGrid) > 1.0) c = inside_limits(nominal, c, L, kFineGrid, 1.0);
  d.excitation = c;
  if (s.friction == FrictionFit::kOffset) {
    // As identify (require_offset_separable): the offset and F_c+ − F_c− are told apart only
    // within the Coulomb widths. Near the design's rest points (q̇ and q̈ both 0, so q̇ grows
    // as t²) the criterion's grid sees them apart, but identify's data do not: it trims the
    // log's ends and the plant lags there. So the design must pass within its widths away
    // from rest, in the middle 90 % of the period, on twice identify's share of the points.
    const int first = kFineGrid / 20, last = kFineGrid - kFineGrid / 20, points = last - first;
    const int needed = static_cast<int>(std::ceil(2 * chain_identification_detail::kOffsetSeparatingShare * points));
    Eigen::VectorXd q(n), qd(n), qdd(n);
    std::vector<int> within(static_cast<std::size_t>(n), 0);
    for (int k = first; k < last; ++k) {
      c.evaluate(c.period * k / kFineGrid, q, qd, qdd);
      for (int j = 0; j < n; ++j) within[static_cast<std::size_t>(j)] += std::abs(qd(j)) < nominal.joint(j).coulomb_width;
    }
    for (int j = 0; j < n; ++j) {
      if (within[static_cast<std::size_t>(j)] >= needed) continue;
      std::ostringstream m;
      m << "excite --friction offset: the design's joint '" << nominal.joint_names()[static_cast<std::size_t>(j)]
        << "' has " << within[static_cast<std::size_t>(j)] << " of " << points
        << " points (the middle 90 % of the period) with |qd| within its Coulomb width "
        << nominal.joint(j).coulomb_width << " rad/s or m/s (limit: " << needed
        << "), too few for identify to tell its torque offset from F_c+ - F_c-; give robot.drives."
        << nominal.joint_names()[static_cast<std::size_t>(j)]
        << ".coulomb_width (a measured sigmoid's 2/phi2), or design for friction coulomb";
      throw Error(m.str());
    }
  }
  const Eigen::VectorXd lambda = information_eigenvalues(nominal, columns, c, s.grid);
  d.parameters = columns.count(n);
  d.condition_number = condition_of(lambda);
  d.log_det = log_det_of(lambda);
  if (!std::isfinite(d.condition_number))
    throw Error("excite: the best design found leaves some of the " + std::to_string(d.parameters) +
                " parameters unexcited (the condition number is infinite): the joints' ranges, velocity or effort "
                "allowances leave too little motion; widen identification range_fraction or effort_fraction, or "
                "lengthen identification.period");
  const KinematicShares shares = kinematic_shares(c, L);
  d.position_share = shares.position;
  d.velocity_share = shares.velocity;
  d.acceleration_share = shares.acceleration;
  effort_ratio(nominal, c, L, kFineGrid, &d.effort_share);
  d.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return d;
}

void write_excitation_file(const std::string& path, const FourierExcitationCoefficients& x,
                           const std::vector<std::string>& joint_names, const std::string& comment) {
  std::ostringstream s;
  s.precision(17);
  s << "# " << comment << "\n"
    << "# q_i(t) = centre_i + sum_l ( sine[l-1][i] sin(l w t) + cosine[l-1][i] cos(l w t) ), w = 2 pi / period\n"
    << "period: " << x.period << "\njoints: [";
  for (std::size_t i = 0; i < joint_names.size(); ++i) s << (i ? ", " : "") << joint_names[i];
  auto row = [&](const Eigen::VectorXd& v) {
    s << "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
    s << "]";
  };
  s << "]\ncentre: ";
  row(x.centre);
  for (const char* key : {"sine", "cosine"}) {
    s << "\n" << key << ":";
    const Eigen::MatrixXd& M = std::string(key) == "sine" ? x.sine : x.cosine;
    for (Eigen::Index l = 0; l < M.rows(); ++l) {
      s << "\n  - ";
      row(M.row(l).transpose());
    }
  }
  s << "\n";
  const std::string text = s.str();
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

FourierExcitationCoefficients load_excitation_file(const std::string& path, const std::vector<std::string>& names) {
  const int n = static_cast<int>(names.size());
  YAML::Node root;
  try {
    root = YAML::Load(read_input_file(path, "excitation file"));
  } catch (const YAML::Exception& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": not an excitation file: " + e.msg);
  }
  auto at = [&](const YAML::Node& node, const std::string& key) {
    return path + ":" + std::to_string(node.Mark().line + 1) + ": " + key;
  };
  if (!root.IsMap()) throw Error(path + ": an excitation file is a map with period, joints, centre, sine, cosine");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "period" && k != "joints" && k != "centre" && k != "sine" && k != "cosine")
      throw Error(at(kv.first, k) + ": unknown key (period, joints, centre, sine, cosine)");
  }
  for (const char* key : {"period", "joints", "centre", "sine", "cosine"})
    if (!root[key]) throw Error(path + ": missing key '" + key + "'");
  FourierExcitationCoefficients x;
  auto scalar = [&](const YAML::Node& node, const std::string& key) {
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(at(node, key) + ": expected a number");
    }
    if (!std::isfinite(v)) throw Error(at(node, key) + " = " + node.as<std::string>() + ": must be finite");
    return v;
  };
  auto vector = [&](const YAML::Node& node, const std::string& key) {
    if (!node.IsSequence() || static_cast<int>(node.size()) != n)
      throw Error(at(node, key) + ": expected a list of " + std::to_string(n) + " numbers (one per joint)");
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = scalar(node[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
    return v;
  };
  x.period = scalar(root["period"], "period");
  if (!(x.period > 0.0)) throw Error(at(root["period"], "period") + " = " + number(x.period) + ": must be > 0");
  const YAML::Node& joints = root["joints"];
  if (!joints.IsSequence() || static_cast<int>(joints.size()) != n)
    throw Error(at(joints, "joints") + ": expected the robot's " + std::to_string(n) + " joint names");
  for (int i = 0; i < n; ++i)
    if (joints[static_cast<std::size_t>(i)].as<std::string>() != names[static_cast<std::size_t>(i)])
      throw Error(at(joints, "joints") + "[" + std::to_string(i) + "] = " +
                  joints[static_cast<std::size_t>(i)].as<std::string>() + ": the robot's joint " +
                  std::to_string(i + 1) + " is '" + names[static_cast<std::size_t>(i)] + "'");
  x.centre = vector(root["centre"], "centre");
  const YAML::Node &sine = root["sine"], &cosine = root["cosine"];
  if (!sine.IsSequence() || !cosine.IsSequence() || sine.size() == 0 || sine.size() != cosine.size())
    throw Error(at(sine, "sine") + ": sine and cosine are lists of as many harmonics (one list of " + std::to_string(n) +
                " numbers each)");
  const Eigen::Index H = static_cast<Eigen::Index>(sine.size());
  x.sine.resize(H, n);
  x.cosine.resize(H, n);
  for (Eigen::Index l = 0; l < H; ++l) {
    x.sine.row(l) = vector(sine[static_cast<std::size_t>(l)], "sine[" + std::to_string(l) + "]").transpose();
    x.cosine.row(l) = vector(cosine[static_cast<std::size_t>(l)], "cosine[" + std::to_string(l) + "]").transpose();
  }
  return x;
}

void check_excitation_inside_limits(const Chain& nominal, const FourierExcitationCoefficients& x,
                                    const std::string& source) {
  const auto& lim = nominal.joint_limits();
  const int n = x.joints();
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int k = 0; k <= kFineGrid; ++k) {
    const double t = x.period * k / kFineGrid;
    x.evaluate(t, q, qd, qdd);
    const Eigen::VectorXd tau = nominal.inverse_dynamics<double>(q, qd, qdd);
    for (int i = 0; i < n; ++i) {
      const bool linear = nominal.joint(i).type == JointType::kPrismatic;
      const auto fail = [&](const std::string& what, double value, const std::string& limit, const std::string& unit) {
        std::ostringstream m;
        m << source << ": joint '" << nominal.joint_names()[static_cast<std::size_t>(i)] << "' reaches " << what
          << " = " << value << " " << unit << " at t = " << t << " s, beyond its " << limit << " " << unit
          << ": a design for another robot or problem? Design one for this problem with robotune excite";
        throw Error(m.str());
      };
      const std::string u = linear ? "m" : "rad";
      if (q(i) < lim.lower[i] || q(i) > lim.upper[i])
        fail("q", q(i), "limits [" + number(lim.lower[i]) + ", " + number(lim.upper[i]) + "]", u);
      if (std::abs(qd(i)) > lim.velocity[i]) fail("|qd|", std::abs(qd(i)), "velocity limit " + number(lim.velocity[i]), u + "/s");
      if (std::abs(tau(i)) > lim.effort[i])
        fail("|tau| (the nominal model's)", std::abs(tau(i)), "effort limit " + number(lim.effort[i]), linear ? "N" : "N m");
    }
  }
}

ExcitationCsvLayout excitation_csv_layout(double period, double step) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw Error("the period " + number(period) + " s of the trajectory must be finite and > 0");
  if (!(step > 0.0) || !std::isfinite(step))
    throw Error("the step " + number(step) + " s of the trajectory must be finite and > 0");
  const double steps = period / step;
  if (!(steps < static_cast<double>(kMaxLogRows)))
    throw Error("a period of " + number(period) + " s at a step of " + number(step) + " s is " + number(steps + 1.0) +
                " rows, more than the " + std::to_string(kMaxLogRows) + " of a log (one hour at 1 kHz)");
  const auto whole = static_cast<long long>(std::floor(steps * (1.0 + 1e-12)));
  const double leftover = period - static_cast<double>(whole) * step;
  ExcitationCsvLayout l;
  l.step = step;
  l.period = period;
  // The last row is at the period: after `whole` steps when the leftover is under half a
  // step (it joins the last step), else after one more, shorter step.
  l.regular = leftover < 0.5 * step ? whole : whole + 1;
  l.rows = l.regular + 1;
  l.last_step = period - static_cast<double>(l.regular - 1) * step;
  l.uniform = std::abs(l.last_step - step) <= 1e-9 * step;
  return l;
}

void write_excitation_csv(const std::string& path, const FourierExcitationCoefficients& x, double step) {
  const int n = x.joints();
  std::vector<std::string> header{"t"};
  for (const char* p : {"q", "qd", "qdd"})
    for (const auto& c : numbered_columns(p, n)) header.push_back(c);
  ExcitationCsvLayout l;
  try {
    l = excitation_csv_layout(x.period, step);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  write_csv(path, header, [&](CsvWriter& w) {
    Eigen::VectorXd q, qd, qdd;
    for (long long k = 0; k < l.rows; ++k) {
      const double t = k < l.regular ? static_cast<double>(k) * step : x.period;
      x.evaluate(t, q, qd, qdd);
      w << t << q << qd << qdd;
      w.end_row();
    }
  });
}

}  // namespace robotune
