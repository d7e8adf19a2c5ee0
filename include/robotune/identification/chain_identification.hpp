#pragma once
//! Identification of the base parameters of any serial chain (`SerialChain<double, N>`):
//!
//! 1. **Excitation** (Swevers et al., "Optimal robot excitation and identification", IEEE
//!    T-RA 1997): per joint a finite Fourier series
//!
//!      q_i(t) = c_i + Σ_{l=1..H} ( a_il sin(l ω t) + b_il cos(l ω t) ),   ω = 2π / period,
//!
//!    with seeded random coefficients a_il, b_il ∈ [−1, 1] / l, centred in the joint range
//!    (±π around 0 where the limits are infinite) and scaled so that the motion stays inside
//!    `range_fraction` of the half range and of the velocity limit, and the nominal model's
//!    inverse-dynamics torque below `effort_fraction` of the effort limit.
//! 2. **Data**: the plant (which carries the payload) tracks the excitation under an
//!    inverse-dynamics controller on the nominal model (RK4, continuous controller, no
//!    saturation, joint-limit excursions recorded). The log holds what sensors give: q
//!    (+ noise_q), the logged q̇ and τ (+ noise_tau); q̈ is estimated from the log, no model
//!    fills it: with noisy q, q, q̇, q̈ come from the zero-phase low-pass of q and central
//!    differences (the path of `estimate_derivatives`), at filter_cutoff or, when it is 0,
//!    at generated_data_cutoff: as high as the encoder noise allows (through q̈ and the
//!    nominal inertia it may add 0.2 of the torque noise), never below ten times the
//!    excitations' highest harmonic (within [1 Hz, 0.2 / step]; at a fixed 20 Hz, encoders
//!    with σ = 1e-5 rad put the UR5's validation RMS at 1.85 σ and 2.28 σ on joints 1 and
//!    2); with exact q, q̈ is the five-point
//!    central difference of the logged q̇,
//!      q̈_k = (q̇_{k−2} − 8 q̇_{k−1} + 8 q̇_{k+1} − q̇_{k+2}) / 12h,   error h⁴ q⁽⁶⁾ / 30
//!    (the SCARA's three-point difference, error h² q⁽⁴⁾/6, leaves relative errors up to
//!    3e-4 on the UR5's well-excited base parameters; this one 7e-8).
//! 3. **Fit** of the base parameters β (`compute_base_parameters`: Y π = Y_b β, β = F π):
//!    Y_b(q_k, q̇_k, q̈_k) β = τ_k, row j weighted 1/σ_j (σ_j = noise_tau_j, or 1 without
//!    torque noise). Baseline: Eigen's ColPivHouseholderQR on the unit-norm-column weighted
//!    regressor (accumulated block by block, so no second copy of it is kept). Estimate:
//!    Ceres, one residual block per sample with the analytic Jacobian (the weighted Y_b
//!    rows), the chosen robust loss, started from β = 0. Standard deviations from
//!    (WᵀW)⁻¹ σ̂², σ̂² = ‖W β̂ − y‖² / (rows − P).
//!    τ is fitted as measured, never filtered. (The SCARA's `estimate_derivatives` filters τ
//!    like q; then the Coulomb columns sgn(q̇) jump where the filtered τ only ramps, which
//!    put UR5 and Panda estimates up to 40 standard deviations off and the validation RMS
//!    up to 6.5 σ; and filtered residuals are coloured, so (WᵀW)⁻¹ σ̂² would understate the
//!    spread by √(1/ν) ≈ 5.5, ν ≈ 0.033 the filter's noise-variance ratio at 20 Hz and
//!    1 kHz. The excitation's harmonics, ≤ H / period = 0.75 Hz, lie far below the cutoff,
//!    where the zero-phase filter's gain 1/(1 + (f/f_c)⁴) is 1 − 2e-6 at 20 Hz and 1 − 1e-4
//!    at the 7.5 Hz floor of a chosen cutoff, so Y(q̂, q̂̇, q̂̈) fits the raw τ without a
//!    matching filter.)
//! 4. **Identified model**: π̂ = π_nom + F⁺ (β̂ − F π_nom), the minimum-norm change of the
//!    nominal parameters with F π̂ = β̂ (F⁺ by CompleteOrthogonalDecomposition); it may be
//!    non-physical and is meant for a controller's inverse dynamics, Y π̂ = Y_b β̂.
//! 4b. **Physically consistent fit** (settings.consistent): every link's ten parameters in
//!    log-Cholesky coordinates (log_cholesky.hpp), the drive parameters bounded below by 0,
//!    fitted by Ceres to the whole weighted regressor (compressed to 14 N rows) from the
//!    nominal model, with a prior on the nominal model of relative weight prior_weight
//!    (`fit_consistent`). Its π̂ is a physical body on every link by construction and
//!    becomes the identified model; consistent_shift says where the base parameters it
//!    implies differ from the linear fit's, in the linear fit's standard deviations.
//! 5. **Validation** on a second simulated trajectory (excitation and noise seed + 1000):
//!    the RMS per joint of the *measured* (unfiltered) τ minus Y_b β̂ evaluated on the
//!    estimated state (β̂ of the identified model: the consistent fit's when it ran). With
//!    a right model it is the torque noise σ_j.
//!
//! Fixed-size chains only (SerialChain<double, N> with N > 0): the simulator's settings are
//! fixed-size.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "robotune/control/controllers.hpp"
#include "robotune/error.hpp"
#include "robotune/identification/data_log.hpp"
#include "robotune/identification/excitation_design.hpp"
#include "robotune/identification/fourier_series.hpp"
#include "robotune/identification/friction_fit.hpp"
#include "robotune/identification/joint_log.hpp"
#include "robotune/identification/log_cholesky.hpp"
#include "robotune/identification/robust_loss.hpp"
#include "robotune/io/interrupt.hpp"
#include "robotune/model/base_parameters.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulator.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! What `identify_chain` does; the names in brackets are the problem-file keys that the
//! messages cite.
struct ChainIdentificationSettings {
  double period = 4.0;               //!< excitation period [s] (identification.period)
  int harmonics = 3;                 //!< Fourier harmonics H (identification.harmonics)
  double duration = 8.0;             //!< fitted log [s] (identification.duration)
  double validation_duration = 4.0;  //!< validation log [s] (identification.validation_duration)
  double step = 1e-3;                //!< simulation and log step [s] (simulation.step)
  //! Per-joint std dev of the encoder noise [rad or m] and of the torque noise [N m or N]
  //! (identification.noise_q, noise_tau); empty: 1e-6 and 0.05 for every joint.
  Eigen::VectorXd noise_q, noise_tau;
  unsigned seed = 7;                 //!< excitation and noise seed (identification.seed)
  double range_fraction = 0.7;       //!< share of the half range and velocity limit used
  double effort_fraction = 0.6;      //!< share of the effort limit the nominal torque may use
  RobustLoss loss = RobustLoss::kNone;  //!< Ceres loss
  double loss_scale = 1.0;           //!< robust-loss scale, in weighted residual units
  //! Zero-phase low-pass cutoff when q is noisy [Hz] (identification.filter_cutoff); 0:
  //! chosen (generated_data_cutoff): the highest cutoff whose encoder noise, through q̈ and the
  //! nominal inertia, adds at most kFilterNoiseShare of the torque noise, but never below ten
  //! times the excitations' highest harmonic (7.5 Hz with 3 harmonics over 4 s; within
  //! [1 Hz, 0.2 / step]). estimate_chain_log and simulate_chain_identification_log take the
  //! cutoff as given: with noisy encoders they need it > 0.
  double filter_cutoff = 0.0;
  double kp = 400.0, kd = 40.0;      //!< K_P [1/s²], K_D [1/s] of the controller that follows the excitation
  //! Also the physically consistent fit (log-Cholesky per link, drives ≥ 0), whose model
  //! becomes the identified one (identification.consistent, robotune identify --consistent).
  bool consistent = false;
  //! Its prior's weight w, relative to the data's own weight of each parameter
  //! (identification.prior_weight; see fit_consistent); the prior is the nominal model.
  double prior_weight = 1e-6;
  //! Which friction the fit takes (identification.friction, identify --friction).
  FrictionFit friction = FrictionFit::kModel;
  //! A constant bias added to the generated torque log per joint [N m or N] (a torque
  //! sensor's or current measurement's offset; identification.torque_offset); empty: none.
  Eigen::VectorXd torque_offset;
  //! The excitation to follow (robotune excite's file, identification.excitation_file)
  //! instead of design_chain_excitation's; the validation trajectory stays a random design.
  std::optional<FourierExcitationCoefficients> excitation;
};

//! How `identify_chain_from_log` reads a recorded log.
struct ChainLogSettings {
  //! The last share of the log's recorded time (pauses not counted: recorded_time_split) held
  //! out for validation (a contiguous block: random samples would leak through the filter)
  //! when no validation log is given (identification.validation_fraction).
  double validation_fraction = 0.25;
  DerivativeMethod derivatives = DerivativeMethod::kFilter;  //!< identification.derivatives
  //! The low-pass cutoff [Hz] (identification.filter_cutoff when the problem writes it);
  //! 0: chosen from the log's spectrum (cutoff_from_spectrum).
  double cutoff = 0.0;
};

//! What `identify_chain_from_log` made of the log.
struct ChainLogReport {
  std::string source, validation_source;  //!< the files (the same file when a block is held out)
  double step = 0.0;                      //!< the median step [s]
  int gaps = 0;                           //!< in the fitted and the held-out part
  double longest_gap = 0.0;               //!< [s]
  bool resampled = false;                 //!< some samples were off the uniform grid
  double cutoff = 0.0;                    //!< the low-pass cutoff used [Hz]
  bool cutoff_from_spectrum = false;      //!< it was chosen from the log
  DerivativeMethod derivatives = DerivativeMethod::kFilter;
  int fit_segments = 0, validation_segments = 0;
  double fit_seconds = 0.0, validation_seconds = 0.0;  //!< of log time, before the trimmed ends
  double split_time = 0.0;  //!< where the held-out block starts [s] (held-out block only)
};

//! The samples `identify_chain` fits or validates on, q̈ estimated from the log.
template <int N>
struct ChainIdentificationLog {
  std::vector<double> t;                      //!< [s]
  std::vector<Vector<double, N>> q, qd, qdd;  //!< as estimated (filtered when q is noisy)
  std::vector<Vector<double, N>> tau;         //!< as measured, never filtered
  bool filtered = false;                      //!< q went through the zero-phase low-pass
  std::size_t size() const { return t.size(); }
};

//! A finite Fourier series in joint space (see the header's comment), analytic q̇, q̈.
template <int N>
class ChainFourierExcitation {
  static_assert(N > 0, "ChainFourierExcitation: a fixed joint count");

 public:
  using V = Vector<double, N>;
  ChainFourierExcitation() = default;
  ChainFourierExcitation(double period, const V& centre, std::vector<V> a, std::vector<V> b)
      : period_(period), centre_(centre), a_(std::move(a)), b_(std::move(b)) {
    if (!(period > 0.0) || !std::isfinite(period))
      throw Error("Fourier excitation: the period " + std::to_string(period) + " s must be finite and > 0");
    if (a_.size() != b_.size() || a_.empty())
      throw Error("Fourier excitation: one sine and one cosine coefficient per harmonic");
  }

  PathSample<N> evaluate(double t) const { return fourier_series_sample<N>(period_, centre_, a_, b_, t); }
  std::vector<double> breakpoints() const { return {}; }  // smooth everywhere
  double period() const { return period_; }
  int harmonics() const { return static_cast<int>(a_.size()); }
  const V& centre() const { return centre_; }
  //! Coefficients of harmonic l = 1..H at index l − 1.
  const std::vector<V>& sine_coefficients() const { return a_; }
  const std::vector<V>& cosine_coefficients() const { return b_; }

 private:
  double period_ = 1.0;
  V centre_ = V::Zero();
  std::vector<V> a_, b_;
};

namespace chain_identification_detail {

//! The grid the excitation is designed on: points per period.
inline constexpr int kDesignGrid = 1000;
//! The design keeps the nominal torque below this share of effort_fraction · effort on its
//! grid, so that between grid points (where the torque can rise by about (ω_τ Δ)²/8 ≈ 4e-4
//! relative for harmonics of the torque up to 14 rad/s, Δ = period / kDesignGrid = 4 ms)
//! it stays below effort_fraction · effort.
inline constexpr double kEffortMargin = 0.99;
//! The most samples one fit takes: Ceres holds the weighted regressor (samples · N × P
//! doubles) once and this code once, 2 · 1e5 · 7 · 70 · 8 B ≈ 0.8 GB for the Panda.
inline constexpr std::size_t kMaxSamples = 100000;

//! The σ of each joint: `given` when it has n entries, `fallback` for all when empty;
//! otherwise an Error naming `key`, the count given and expected. Negative or non-finite
//! entries are errors too.
Eigen::VectorXd per_joint(const Eigen::VectorXd& given, int n, double fallback, const char* key);

//! Settings that cannot describe a run (non-positive step, period, durations, gains,
//! cutoff, loss scale, fractions outside (0, 1]): an Error naming the key and value.
void check_settings(const ChainIdentificationSettings& s);

//! The share of a joint's torque noise σ_τ that encoder noise may add through the filtered
//! q̈ when generated data choose their cutoff (0.2: the torque residual's RMS grows by
//! √(1 + 0.2²) − 1 = 2 % on the nominal model's inertia; the plant's payload and the q̇
//! noise add a little more: 0.3 gave 6 % to 9 % on the UR5's joints 1 and 2, and a fit's
//! final cost 5.1 % above ½ rows).
inline constexpr double kFilterNoiseShare = 0.2;
//! The RMS of the q̈ that unit white encoder noise leaves after filter_chain_log's path (the
//! zero-phase low-pass at `cutoff`, the central second difference) at step h, from the two
//! filters' frequency responses (away from the trimmed ends).
double acceleration_noise_gain(double cutoff, double h);
//! The cutoff of generated data (ChainIdentificationSettings::filter_cutoff = 0): the largest
//! f in [cutoff_for_bandwidth(bandwidth, h), 0.2 / h] (bisection on acceleration_noise_gain)
//! with ‖(|B_j1| σ_q1, …, |B_jN| σ_qN)‖ · gain(f) ≤ kFilterNoiseShare · σ_τj on every joint j
//! (a joint without torque noise allows none: the lower end), `inertia` the largest |B_ji| of
//! the nominal model along the excitations; the lower end when even that adds more.
double generated_data_cutoff(double bandwidth, double h, const Eigen::VectorXd& sigma_q,
                             const Eigen::VectorXd& sigma_tau, const Eigen::MatrixXd& inertia);

//! The weighted least-squares fit of `identify_chain` on W (rows · P, row-major: one sample
//! is `rows_per_sample` consecutive rows) and y.
struct Fit {
  Eigen::VectorXd estimate, baseline, std_dev;
  double condition_number = 0.0;  //!< 2-norm, unit-norm columns of W
  int rank = 0;                   //!< numerical rank of W (ColPivHouseholderQR)
  double residual_rms = 0.0;      //!< weighted residual RMS at the estimate
  std::string solver_report;      //!< Ceres' BriefReport
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  //!< Ceres' ½‖r‖² (robust loss applied) at β = 0 and at β̂
};
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
//! W's rank below its columns: the data do not excite every base parameter.
struct UnexcitedParameters : NumericalFailure {
  int rank = 0, columns = 0;
  UnexcitedParameters(const std::string& message, int r, int c) : NumericalFailure(message), rank(r), columns(c) {}
};
//! Throws UnexcitedParameters when W is rank-deficient, NumericalFailure for a zero or
//! non-finite column or when Ceres fails (Interrupted on a stop request).
Fit fit_base_parameters(const RowMatrix& W, const Eigen::VectorXd& y, int rows_per_sample,
                        RobustLoss loss, double loss_scale);

//! [W y] compressed to its triangular factor, W streamed row by row (W = Q R, [z; ρ] = Qᵀ y),
//! so that ‖W π − y‖² = ‖R π − z‖² + ρ² for every π without keeping W.
class RowCompressor {
 public:
  explicit RowCompressor(int columns);
  //! Appends one row of W (columns() entries) and its entry of y.
  void add(const double* row, double y);
  //! The factor of the rows so far.
  void finish(Eigen::MatrixXd& R, Eigen::VectorXd& z, double& rest_sq);
  Eigen::Index rows() const { return rows_; }

 private:
  void reduce();
  Eigen::MatrixXd M_;
  Eigen::Index fill_, rows_ = 0;
  int columns_;
};

//! The physically consistent fit (log_cholesky.hpp): every link's ten parameters in
//! log-Cholesky coordinates, the 4 n drive parameters (I_m, F_v, F_c+, F_c−) bounded below by
//! 0, Ceres' Levenberg–Marquardt on
//!
//!   ‖R π(θ) − z‖² + w Σ_c ‖W_c‖² (π_c(θ) − π_prior,c)²,
//!
//! R, z the compressed full regressor (14 n columns, RowCompressor), ‖W_c‖ its column norms
//! (the mean of the non-zero ones for a column the data do not excite): the prior's weight
//! w is relative to what the data say about each parameter, and pins the combinations the
//! data cannot see. Started from `start` (moved onto a physical body if it is not one).
struct ConsistentFit {
  Eigen::VectorXd parameters;  //!< π̂, 14 n, a physical body on every link (then the extra unknowns)
  std::vector<int> nonphysical_links;  //!< of π̂ (empty unless the solver failed)
  double residual_rms = 0.0;   //!< weighted data residual RMS at π̂ (the prior not included)
  std::string solver_report;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
};
//! `zero_drives` (empty, or 4 n flags): drive parameters held at 0 (a fit without Coulomb
//! friction). `extra` free unknowns follow π in R's columns (the torque offsets), unbounded,
//! with the prior too. `symmetric_coulomb`: F_c+ = F_c− on every joint.
ConsistentFit fit_consistent(const Eigen::MatrixXd& R, const Eigen::VectorXd& z, double rest_sq, Eigen::Index rows,
                             int links, const Eigen::VectorXd& start, const Eigen::VectorXd& prior,
                             double prior_weight, const std::vector<bool>& zero_drives = {}, int extra = 0,
                             bool symmetric_coulomb = false);

//! The links (0-based) whose ten parameters in π (SerialChain order, 14 n entries) are not a
//! physical body, and whether every drive parameter is ≥ 0.
std::vector<int> nonphysical_links(const Eigen::VectorXd& pi, int links);
bool drives_nonnegative(const Eigen::VectorXd& pi, int links);

//! FrictionFit::kOffset tells joint j's torque offset from F_c+ − F_c− only by the samples
//! whose |q̇_j| is within its Coulomb width w_j (there tanh²(q̇/w) < 1); elsewhere the two
//! columns are one. Throws an Error naming the joint, w, and how many of the `samples` are
//! within it when fewer than kOffsetSeparatingShare of them (and 20) are.
inline constexpr double kOffsetSeparatingShare = 0.01;
void require_offset_separable(const std::vector<std::string>& joints, const std::vector<double>& widths,
                              const std::vector<int>& within, int samples);

//! Lower and upper bounds of joint i's excitation range: its limits; ±π around 0 where
//! both are infinite, a 2π range against the finite one where only one is. An Error for
//! limits without width (lower = upper), naming the joint (`name`): no excitation can move it.
template <int N>
std::pair<double, double> excitation_range(const JointLimits<N>& lim, int i, const std::string& name) {
  const bool lo = std::isfinite(lim.lower[i]), hi = std::isfinite(lim.upper[i]);
  if (lo && hi && !(lim.upper[i] > lim.lower[i])) {
    std::ostringstream m;
    m << "joint " << i + 1 << " ('" << name << "'): its limits [" << lim.lower[i] << ", " << lim.upper[i]
      << "] leave it no range: an excitation cannot move it, and identification needs every joint moved "
         "(give it a range, or make it a fixed joint in the robot file)";
    throw Error(m.str());
  }
  if (lo && hi) return {lim.lower[i], lim.upper[i]};
  if (lo) return {lim.lower[i], lim.lower[i] + 2.0 * kPi};
  if (hi) return {lim.upper[i] - 2.0 * kPi, lim.upper[i]};
  return {-kPi, kPi};
}

}  // namespace chain_identification_detail

//! The excitation of `nominal`: inside `range_fraction` of each joint's half range (about
//! its centre) and of its velocity limit, checked on a 1000-point grid per period with the
//! bound on what a peak can add between grid points (Δ²/8 · max|f̈|, max|f̈| bounded by
//! Σ_l (lω)² √(a_l² + b_l²)), so that it holds for every t; the inverse-dynamics torque of
//! the nominal model below effort_fraction · effort on that grid (joints with a high
//! torque are shrunk, then all joints together by the largest common factor that fits,
//! found by bisection). Error when the torque at the centre of the ranges (at rest)
//! already exceeds the limit.
template <class Chain>
ChainFourierExcitation<Chain::kDof> design_chain_excitation(const Chain& nominal, double period, int harmonics,
                                                            unsigned seed, double range_fraction = 0.7,
                                                            double effort_fraction = 0.6) {
  constexpr int N = Chain::kDof;
  static_assert(N > 0, "design_chain_excitation: a fixed-size chain (SerialChain<double, N>)");
  using V = Vector<double, N>;
  using chain_identification_detail::kDesignGrid;
  if (harmonics < 1) throw Error("identification.harmonics = " + std::to_string(harmonics) + ": at least 1");
  if (!(period > 0.0) || !std::isfinite(period))
    throw Error("identification.period = " + std::to_string(period) + " s: must be finite and > 0");
  if (!(range_fraction > 0.0 && range_fraction <= 1.0) || !(effort_fraction > 0.0 && effort_fraction <= 1.0))
    throw Error("Fourier excitation: range_fraction and effort_fraction must lie in (0, 1]");
  const auto& lim = nominal.joint_limits();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  V centre, half;
  for (int i = 0; i < N; ++i) {
    const std::string& name = nominal.joint_names()[static_cast<std::size_t>(i)];
    const auto [lo, hi] = chain_identification_detail::excitation_range(lim, i, name);
    centre(i) = 0.5 * (lo + hi);
    half(i) = 0.5 * (hi - lo) * range_fraction;
  }
  std::vector<V> a(static_cast<std::size_t>(harmonics)), b(a.size());
  for (std::size_t l = 0; l < a.size(); ++l)
    for (int i = 0; i < N; ++i) {
      a[l](i) = u(rng) / static_cast<double>(l + 1);
      b[l](i) = u(rng) / static_cast<double>(l + 1);
    }
  auto scale_joint = [&](int i, double f) {
    for (std::size_t l = 0; l < a.size(); ++l) {
      a[l](i) *= f;
      b[l](i) *= f;
    }
  };
  const double w = 2.0 * kPi / period, grid = period / kDesignGrid;
  {  // position and velocity: both scale linearly with the amplitude
    const ChainFourierExcitation<N> unit(period, centre, a, b);
    V peak_q = V::Zero(), peak_qd = V::Zero(), bound_qdd = V::Zero(), bound_qddd = V::Zero();
    for (int k = 0; k < kDesignGrid; ++k) {
      const PathSample<N> s = unit.evaluate(k * grid);
      peak_q = peak_q.cwiseMax((s.position - centre).cwiseAbs());
      peak_qd = peak_qd.cwiseMax(s.velocity.cwiseAbs());
    }
    for (std::size_t l = 0; l < a.size(); ++l) {
      const double wl = w * static_cast<double>(l + 1);
      const V amp = (a[l].cwiseAbs2() + b[l].cwiseAbs2()).cwiseSqrt();
      bound_qdd += wl * wl * amp;
      bound_qddd += wl * wl * wl * amp;
    }
    const double between = grid * grid / 8.0;  // a peak between grid points adds ≤ Δ²/8 · max|f̈|
    for (int i = 0; i < N; ++i) {
      double f = half(i) / (peak_q(i) + between * bound_qdd(i));
      if (std::isfinite(lim.velocity[i]))
        f = std::min(f, range_fraction * lim.velocity[i] / (peak_qd(i) + between * bound_qddd(i)));
      scale_joint(i, f);
    }
  }
  const double target = chain_identification_detail::kEffortMargin * effort_fraction;
  // The largest ratio |τ_i| / effort_i of the nominal model on the grid, with the
  // coefficients scaled by s.
  V ratio = V::Zero();
  auto peak_ratio = [&](double s) {
    std::vector<V> as = a, bs = b;
    for (std::size_t l = 0; l < a.size(); ++l) {
      as[l] *= s;
      bs[l] *= s;
    }
    const ChainFourierExcitation<N> ex(period, centre, std::move(as), std::move(bs));
    ratio.setZero();
    for (int k = 0; k < kDesignGrid; ++k) {
      const PathSample<N> p = ex.evaluate(k * grid);
      const V tau = nominal.template inverse_dynamics<double>(p.position, p.velocity, p.acceleration);
      for (int i = 0; i < N; ++i)
        if (std::isfinite(lim.effort[i])) ratio(i) = std::max(ratio(i), std::abs(tau(i)) / lim.effort[i]);
    }
    return ratio.maxCoeff();
  };
  // First shrink the joints whose own torque is high (mostly their own inertia).
  for (int iter = 0; iter < 30 && peak_ratio(1.0) > target; ++iter)
    for (int i = 0; i < N; ++i)
      if (ratio(i) > target) scale_joint(i, std::max(0.5, 0.97 * target / ratio(i)));
  if (peak_ratio(1.0) > target) {
    // Then every joint together, by bisection on a common factor: a joint's torque can
    // come from the others' motion (gravity on the shoulder from the elbow's angle).
    if (peak_ratio(0.0) > target) {
      Eigen::Index worst = 0;
      ratio.maxCoeff(&worst);
      std::ostringstream m;
      m << "Fourier excitation: the nominal model's torque on joint " << worst + 1 << " at the centre of the joint "
        << "ranges is " << ratio(worst) * lim.effort[worst] << " N m, above effort_fraction * effort = "
        << effort_fraction << " * " << lim.effort[worst] << " N m: no motion about it stays below the limit";
      throw Error(m.str());
    }
    double lo = 0.0, hi = 1.0;
    for (int iter = 0; iter < 30; ++iter) {
      const double mid = 0.5 * (lo + hi);
      (peak_ratio(mid) > target ? hi : lo) = mid;
    }
    for (int i = 0; i < N; ++i) scale_joint(i, lo);
  }
  return ChainFourierExcitation<N>(period, centre, a, b);
}

//! q̈ by the five-point central difference of the logged q̇ (exact q; see the header's
//! comment), the first and last two samples dropped. Requires a uniform step `h` and
//! at least 5 samples.
template <int N>
void differentiate_chain_velocity(ChainIdentificationLog<N>& log, double h) {
  const std::size_t n = log.size();
  if (n < 5) throw Error("identification: at least 5 samples are needed to differentiate the logged velocity");
  log.qdd.assign(n, Vector<double, N>::Zero());
  for (std::size_t k = 2; k + 2 < n; ++k)
    log.qdd[k] = (log.qd[k - 2] - 8.0 * log.qd[k - 1] + 8.0 * log.qd[k + 1] - log.qd[k + 2]) / (12.0 * h);
  auto cut = [n](auto& v) {
    if (v.size() != n) return;  // a column the log does not have
    v.erase(v.end() - 2, v.end());
    v.erase(v.begin(), v.begin() + 2);
  };
  cut(log.t);
  cut(log.q);
  cut(log.qd);
  cut(log.qdd);
  cut(log.tau);
  log.filtered = false;
}

//! The noisy-encoder path (the generic-N `estimate_derivatives`): q through the zero-phase
//! Butterworth low-pass at `cutoff` [Hz], q̇ and q̈ by central differences of the filtered
//! q (errors h² q⁽³⁾/6 and h² q⁽⁴⁾/12), the first and last ⌈2 rate / cutoff⌉ samples (where
//! the filter's end effects spoil q̈) dropped; τ is kept as measured (see the header's
//! comment). Requires a uniform step `h`.
template <int N>
void filter_chain_log(ChainIdentificationLog<N>& log, double h, double cutoff) {
  const std::size_t n = log.size();
  const double rate = 1.0 / h;
  const std::size_t trim = static_cast<std::size_t>(std::ceil(2.0 * rate / cutoff));
  if (n < 2 * trim + 3) {
    log = ChainIdentificationLog<N>{};  // too short: no usable sample (the caller reports the counts)
    return;
  }
  std::vector<double> ch(n);
  std::vector<Vector<double, N>> q(n), qd(n), qdd(n);
  for (int i = 0; i < N; ++i) {
    for (std::size_t k = 0; k < n; ++k) ch[k] = log.q[k](i);
    const std::vector<double> f = zero_phase_lowpass(ch, cutoff, rate);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      q[k](i) = f[k];
      qd[k](i) = (f[k + 1] - f[k - 1]) / (2.0 * h);
      qdd[k](i) = (f[k + 1] - 2.0 * f[k] + f[k - 1]) / (h * h);
    }
  }
  const auto b = static_cast<std::ptrdiff_t>(trim), e = static_cast<std::ptrdiff_t>(n - trim);
  auto keep = [&](auto& out, const auto& in) { out.assign(in.begin() + b, in.begin() + e); };
  ChainIdentificationLog<N> out;
  keep(out.t, log.t);
  keep(out.q, q);
  keep(out.qd, qd);
  keep(out.qdd, qdd);
  keep(out.tau, log.tau);
  out.filtered = true;
  log = std::move(out);
}

//! Simulates `plant` tracking `excitation` for `duration` under the inverse-dynamics
//! controller on `nominal` (K_P, K_D of the settings) and logs what sensors give: q +
//! noise_q, the plant's q̇, τ + noise_tau (noise seed `noise_seed`); qdd is empty. A diverged
//! run is a NumericalFailure carrying the run's message; a stop request ends it with
//! Interrupted.
template <class Chain>
ChainIdentificationLog<Chain::kDof> simulate_chain_raw_log(
    const Chain& plant, const Chain& nominal, const ChainFourierExcitation<Chain::kDof>& excitation,
    double duration, const ChainIdentificationSettings& settings, unsigned noise_seed) {
  constexpr int N = Chain::kDof;
  static_assert(N > 0, "simulate_chain_raw_log: a fixed-size chain (SerialChain<double, N>)");
  using V = Vector<double, N>;
  const Eigen::VectorXd sq = chain_identification_detail::per_joint(settings.noise_q, N, 1e-6, "identification.noise_q");
  const Eigen::VectorXd st =
      chain_identification_detail::per_joint(settings.noise_tau, N, 0.05, "identification.noise_tau");
  const SetpointTable<N> table =
      timed_setpoint_table<N>(excitation.breakpoints(), duration, settings.step, [&](double t) {
        const PathSample<N> s = excitation.evaluate(t);
        return JointSetpoint<N>{s.position, s.velocity, s.acceleration};
      });
  ControllerGains<double, N> gains;
  gains.kp.setConstant(settings.kp);
  gains.kd.setConstant(settings.kd);
  const InverseDynamicsController<Chain, double> controller(nominal, gains);
  SimulationSettings<N> sim;
  sim.sample_stride = 0;  // continuous
  sim.saturate = false;
  sim.stop_at_joint_limit = false;  // record the excursion, keep every sample
  sim.record_log = true;
  const V q0 = table.nodes.front().q, qd0 = table.nodes.front().qd;
  const SimulationResult<double, N> run = simulate_rk4(plant, controller, table, sim, q0, qd0);
  if (run.status == SimulationStatus::kInterrupted) throw Interrupted("identification: " + run.message);
  if (run.status == SimulationStatus::kDiverged)
    throw NumericalFailure("identification: the excitation run diverged: " + run.message);

  ChainIdentificationLog<N> log;
  std::mt19937_64 rng(static_cast<std::uint64_t>(noise_seed) * 7919u + 17u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t n = run.log.size();
  log.t.reserve(n);
  log.q.reserve(n);
  log.qd.reserve(n);
  log.tau.reserve(n);
  for (const LogRow<N>& row : run.log) {
    V q = row.q, tau = row.tau;
    for (int i = 0; i < N; ++i) {
      if (sq(i) > 0) q(i) += sq(i) * normal(rng);
      if (st(i) > 0) tau(i) += st(i) * normal(rng);
      if (settings.torque_offset.size() == N) tau(i) += settings.torque_offset(i);
    }
    log.t.push_back(row.t);
    log.q.push_back(q);
    log.qd.push_back(row.qd);
    log.tau.push_back(tau);
  }
  return log;
}

template <int N>
ChainIdentificationLog<N> estimate_chain_log(ChainIdentificationLog<N> log, const ChainIdentificationSettings& settings);

//! simulate_chain_raw_log, then q̈ (and with noisy encoders q, q̇) estimated from the log
//! (see the header's comment).
template <class Chain>
ChainIdentificationLog<Chain::kDof> simulate_chain_identification_log(
    const Chain& plant, const Chain& nominal, const ChainFourierExcitation<Chain::kDof>& excitation,
    double duration, const ChainIdentificationSettings& settings, unsigned noise_seed) {
  return estimate_chain_log(simulate_chain_raw_log(plant, nominal, excitation, duration, settings, noise_seed), settings);
}

//! q̈ (and with noisy encoders q, q̇) of a raw generated log (see the header's comment).
template <int N>
ChainIdentificationLog<N> estimate_chain_log(ChainIdentificationLog<N> log, const ChainIdentificationSettings& settings) {
  const Eigen::VectorXd sq = chain_identification_detail::per_joint(settings.noise_q, N, 1e-6, "identification.noise_q");
  const bool noisy_q = (sq.array() > 0.0).any();
  if (noisy_q) {
    if (!(settings.filter_cutoff > 0.0)) {
      std::ostringstream s;
      s << "estimate_chain_log: identification.filter_cutoff = " << settings.filter_cutoff
        << " Hz with noisy encoders; set it (identify_chain chooses it when it is 0)";
      throw Error(s.str());
    }
    filter_chain_log(log, settings.step, settings.filter_cutoff);
  } else if (log.size() >= 5) {
    differentiate_chain_velocity(log, settings.step);
  } else {
    log = ChainIdentificationLog<N>{};
  }
  return log;
}

//! A raw log (simulate_chain_raw_log) as load_joint_log would read it from a file:
//! t, q, tau, and q̇ with `with_velocity`; rows numbered from 2 as in a CSV with a header.
template <int N>
JointLog joint_log_of(const ChainIdentificationLog<N>& raw, const std::string& source, bool with_velocity = false) {
  JointLog out;
  out.source = source;
  out.t = raw.t;
  const Eigen::Index n = static_cast<Eigen::Index>(raw.size());
  out.q.resize(n, N);
  out.tau.resize(n, N);
  if (with_velocity) out.qd.resize(n, N);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    out.q.row(k) = raw.q[i].transpose();
    out.tau.row(k) = raw.tau[i].transpose();
    if (with_velocity) out.qd.row(k) = raw.qd[i].transpose();
    out.rows.push_back(i + 2);
  }
  return out;
}

//! The result of `identify_chain`: β (base parameters of the nominal chain's
//! `compute_base_parameters`) with truth, estimate and statistics, and the identified model.
template <class Chain>
struct ChainIdentification {
  static constexpr int N = Chain::kDof;
  BaseParameterSet base;           //!< of the nominal chain
  Eigen::VectorXd truth;           //!< F π_plant
  Eigen::VectorXd estimate;        //!< Ceres, started from β = 0
  Eigen::VectorXd baseline;        //!< ColPivHouseholderQR
  Eigen::VectorXd std_dev;         //!< from (WᵀW)⁻¹ σ̂², the residuals' variance σ̂²
  Eigen::VectorXd relative_error;  //!< (β̂ − β) / |β|, or β̂ − β where β = 0
  Eigen::VectorXd validation_rms_torque;  //!< per joint [N m or N], second trajectory (seed + 1000)
  //! The same RMS for the nominal model as given (its own parameters and drives, no offsets):
  //! what identification gains over the model a controller has (for a robot file written from
  //! a published identification, that publication's model less the friction the file omits).
  Eigen::VectorXd nominal_validation_rms_torque;
  int samples = 0;                 //!< fitted samples (N equations each)
  double condition_number = 0;     //!< 2-norm, unit-norm columns of the weighted base regressor
  double filter_cutoff = 0;        //!< the derivative filter's cutoff [Hz] (settings.filter_cutoff, or chosen)
  std::vector<int> poorly_excited;  //!< indices in β with std_dev > 10 % of |β̂|
  Chain model;                     //!< nominal.with_parameters(π̂), F π̂ = β̂
  ChainFourierExcitation<N> excitation, validation_excitation;
  ChainIdentificationLog<N> data, validation;  //!< what was fitted, what was validated on
  double residual_rms = 0;         //!< weighted residual RMS of the fit
  std::string solver_report;       //!< Ceres' BriefReport
  int solver_iterations = 0;
  double solver_initial_cost = 0;  //!< Ceres' cost ½ Σ ρ(‖r_k‖²) at its start β = 0
  double solver_final_cost = 0;    //!< and at β̂
  double wall_time_s = 0;          //!< the whole identify_chain call
  //! The links (0-based) where the linear fit's model (π_nom + F⁺(β̂ − F π_nom)) is not a
  //! physical body (log_cholesky.hpp's physical_link), and whether its drives are ≥ 0.
  std::vector<int> linear_nonphysical_links;
  bool linear_drives_nonnegative = true;
  // The physically consistent fit (settings.consistent):
  bool consistent = false;             //!< it ran, and `model` is its estimate
  Eigen::VectorXd consistent_estimate;  //!< F π̂ of its model (the base parameters it implies)
  //! (β_consistent − β̂) / std_dev per base parameter: where the two fits differ, in the
  //! linear fit's standard deviations.
  Eigen::VectorXd consistent_shift;
  double consistent_residual_rms = 0;  //!< its weighted data residual RMS (the linear one: residual_rms)
  std::string consistent_report;       //!< Ceres' BriefReport
  int consistent_iterations = 0;
  double consistent_initial_cost = 0;  //!< Ceres' cost at its start (the nominal model)
  double consistent_final_cost = 0;
  //! Every link of `model` is a physical body and its drive parameters are ≥ 0.
  bool physically_consistent = false;
  FrictionFit friction = FrictionFit::kModel;  //!< the friction the fit took
  //! With FrictionFit::kCoulomb or kOffset: the per-joint torque offsets o fitted with the base
  //! parameters (τ = Y_b β + o) and their standard deviations; empty otherwise.
  Eigen::VectorXd offset, offset_std_dev;
  //! The fitted log as the sensors gave it (t, q, τ; q̇ as logged), for generated data.
  ChainIdentificationLog<N> raw_data;
  //! From a recorded log (identify_chain_from_log): then truth and relative_error are empty,
  //! there is no excitation, and `log` says how the log was read.
  bool from_log = false;
  ChainLogReport log;
  //! The base parameters `model` implies: consistent_estimate, or estimate.
  const Eigen::VectorXd& model_base_parameters() const { return consistent ? consistent_estimate : estimate; }

  //! Whether β_i is well excited (not in poorly_excited).
  bool well_excited(int i) const {
    return std::find(poorly_excited.begin(), poorly_excited.end(), i) == poorly_excited.end();
  }
  std::string brief_report() const {
    std::ostringstream s;
    s.precision(4);
    auto list = [&s](const Eigen::VectorXd& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? " " : "") << v(i);
    };
    double worst = 0.0;
    for (Eigen::Index i = 0; i < relative_error.size(); ++i)
      if (well_excited(static_cast<int>(i))) worst = std::max(worst, std::abs(relative_error(i)));
    s << "chain identification: " << base.rank << " base parameters from " << samples << " samples of " << N
      << " joints; condition number " << condition_number << "; " << poorly_excited.size() << " poorly excited; ";
    if (from_log) s << "from " << log.source << "; held-out torque RMS [";
    else s << "max relative error of the well-excited " << worst << "; validation torque RMS [";
    list(validation_rms_torque);
    s << "] (the nominal model's [";
    list(nominal_validation_rms_torque);
    s << "]); " << wall_time_s << " s; Ceres: " << solver_report;
    return s.str();
  }
};

namespace chain_identification_detail {

//! The fit of `identify_chain` on r.data (r.base set): the weighted base regressor, the
//! linear fit, its model, and the consistent fit when the settings ask for it; fills r's
//! estimate, statistics, model and physical flags.
template <class Chain>
void fit_samples(const Chain& nominal, const ChainIdentificationSettings& settings, const Eigen::VectorXd& sigma_tau,
                 ChainIdentification<Chain>& r) {
  constexpr int N = Chain::kDof;
  using V = Vector<double, N>;
  namespace detail = chain_identification_detail;
  const int P = r.base.rank;
  const Eigen::VectorXd pi_nominal = nominal.parameters();
  r.samples = static_cast<int>(r.data.size());
  // Weighted base regressor W and torques y, row j of a sample scaled by 1/σ_j; for the
  // consistent fit the whole weighted regressor too, compressed as it streams.
  V weight;
  for (int j = 0; j < N; ++j) weight(j) = sigma_tau(j) > 0 ? 1.0 / sigma_tau(j) : 1.0;
  // The fit's unknowns θ: β = T θ (T a 0/1 matrix: the Coulomb base parameters dropped with
  // FrictionFit::kViscous, each joint's Fc+ and Fc− made one with kCoulomb), then the N
  // offsets with kCoulomb and kOffset.
  r.friction = settings.friction;
  if (settings.friction == FrictionFit::kOffset) {
    std::vector<double> widths(N);
    std::vector<int> within(N, 0);
    for (int j = 0; j < N; ++j) {
      widths[static_cast<std::size_t>(j)] = nominal.joint(j).coulomb_width;
      for (std::size_t k = 0; k < r.data.size(); ++k) within[static_cast<std::size_t>(j)] += std::abs(r.data.qd[k](j)) < widths[static_cast<std::size_t>(j)];
    }
    detail::require_offset_separable(nominal.joint_names(), widths, within, static_cast<int>(r.data.size()));
  }
  const FrictionColumns fc = friction_columns(r.base, N, settings.friction);
  const Eigen::MatrixXd& T = fc.T;
  const int Q = static_cast<int>(T.cols()), K = Q + (fc.offsets ? N : 0);
  detail::RowMatrix W(static_cast<Eigen::Index>(r.data.size()) * N, K);
  Eigen::VectorXd y(W.rows());
  constexpr int kFull = Chain::kNumParameters;
  std::unique_ptr<detail::RowCompressor> full;
  if (settings.consistent) full = std::make_unique<detail::RowCompressor>(kFull + (fc.offsets ? N : 0));
  for (std::size_t k = 0; k < r.data.size(); ++k) {
    const auto Y = nominal.template regressor<double>(r.data.q[k], r.data.qd[k], r.data.qdd[k]);
    const Eigen::Index row = static_cast<Eigen::Index>(k) * N;
    Eigen::Matrix<double, N, Eigen::Dynamic> Yb(N, P);
    for (int c = 0; c < P; ++c) Yb.col(c) = Y.col(r.base.columns[static_cast<std::size_t>(c)]).cwiseProduct(weight);
    W.block(row, 0, N, Q) = Yb * T;
    if (fc.offsets) W.block(row, Q, N, N) = Eigen::Matrix<double, N, N>(weight.asDiagonal());
    y.segment<N>(row) = r.data.tau[k].cwiseProduct(weight);
    if (full) {
      Eigen::Matrix<double, N, Eigen::Dynamic, Eigen::RowMajor> Yw(N, kFull + (fc.offsets ? N : 0));
      Yw.leftCols(kFull) = weight.asDiagonal() * Y;
      if (fc.offsets) Yw.rightCols(N) = Eigen::Matrix<double, N, N>(weight.asDiagonal());
      for (int j = 0; j < N; ++j) full->add(Yw.row(j).data(), y(row + j));
    }
  }
  {  // a parameter the data do not excite at all: an input error naming it and the still joints
    const Eigen::VectorXd norms = W.leftCols(Q).colwise().norm().transpose();
    for (int c = 0; c < Q; ++c) {
      if (norms(c) != 0.0) continue;  // a non-finite one is fit_base_parameters' NumericalFailure
      Eigen::Index b = 0;
      T.col(c).cwiseAbs().maxCoeff(&b);
      std::string still;
      for (int j = 0; j < N; ++j) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& q : r.data.q) lo = std::min(lo, q(j)), hi = std::max(hi, q(j));
        if (hi > lo) continue;
        still += std::string(still.empty() ? "'" : ", '") + nominal.joint_names()[static_cast<std::size_t>(j)] + "'";
      }
      const std::string& name = r.base.names[static_cast<std::size_t>(b)];
      const bool coulomb = name.rfind("Fc", 0) == 0;  // F_c+ or F_c−: a zero column when the joint never moves that way
      throw Error((r.from_log ? r.log.source + ": " : std::string("identification: ")) +
                  "the data do not excite base parameter " + std::to_string(b) + " (" + name +
                  "): its regressor column is zero" + (still.empty() ? "" : "; joint(s) " + still + " do not move in them") +
                  (coulomb && still.empty() ? "; a Coulomb coefficient's column is zero where its joint never moves "
                                              "that way (F_c+: qd > 0, F_c-: qd < 0)"
                                            : "") +
                  ". Every joint must move (and each base parameter be excited) for the fit");
    }
  }
  const detail::Fit fit = [&] {
    try {
      return detail::fit_base_parameters(W, y, N, settings.loss, settings.loss_scale);
    } catch (const detail::UnexcitedParameters& e) {
      if (!r.from_log) throw;  // generated data: the problem's excitation settings (its hint)
      // A log's motion is the input: an input error, with the log's remedy. The usual exact
      // cause with Coulomb friction: a joint that turns one way only (beyond its Coulomb
      // width), whose F_c column is then its viscous one's sign, or its torque offset.
      std::string one_way;
      if (settings.friction != FrictionFit::kViscous)
        for (int j = 0; j < N; ++j) {
          const double w = nominal.joint(j).coulomb_width;
          bool up = false, down = false;
          for (const auto& qd : r.data.qd) up = up || qd(j) > w, down = down || qd(j) < -w;
          if (up != down)
            one_way += std::string(one_way.empty() ? "'" : ", '") + nominal.joint_names()[static_cast<std::size_t>(j)] + "'";
        }
      std::ostringstream m;
      m << r.log.source << ": the log's motion does not excite every base parameter (rank " << e.rank << " of "
        << e.columns << " in the fitted part, " << r.log.fit_seconds << " s)";
      if (!one_way.empty())
        m << "; joint(s) " << one_way << " turn one way only in it, so their Coulomb friction"
          << (fc.offsets ? " and torque offset" : "") << " cannot be told apart: a log where they turn both ways, "
          << "or --friction viscous";
      m << ". Fit a log of a richer motion (robotune excite designs one), or a longer one"
        << (r.log.validation_source == r.log.source ? " (or hold out less: identification.validation_fraction)" : "");
      throw Error(m.str());
    }
  }();
  W.resize(0, 0);
  // Back to β (T's rows have one 1 at most: a β shares its θ's value and std dev; a dropped
  // Coulomb parameter is 0, with std dev 0).
  r.estimate = T * fit.estimate.head(Q);
  r.baseline = T * fit.baseline.head(Q);
  r.std_dev = T * fit.std_dev.head(Q);
  if (fc.offsets) {
    r.offset = fit.estimate.tail(N);
    r.offset_std_dev = fit.std_dev.tail(N);
  }
  r.condition_number = fit.condition_number;
  r.residual_rms = fit.residual_rms;
  r.solver_report = fit.solver_report;
  r.solver_iterations = fit.iterations;
  r.solver_initial_cost = fit.initial_cost;
  r.solver_final_cost = fit.final_cost;
  for (int i = 0; i < P; ++i)
    if (r.std_dev(i) > 0.1 * std::abs(r.estimate(i))) r.poorly_excited.push_back(i);

  // π̂ = π_nom + F⁺ (β̂ − F π_nom): the minimum-norm change with F π̂ = β̂.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(r.base.full_to_base);
  const Eigen::VectorXd pi_hat = pi_nominal + cod.solve(Eigen::VectorXd(r.estimate - r.base.full_to_base * pi_nominal));
  r.model = nominal.with_parameters(typename Chain::Parameters(pi_hat));
  r.linear_nonphysical_links = detail::nonphysical_links(pi_hat, N);
  r.linear_drives_nonnegative = detail::drives_nonnegative(pi_hat, N);
  if (full) {  // log-Cholesky from the nominal model, which is also the prior
    Eigen::MatrixXd R;
    Eigen::VectorXd z;
    double rest_sq = 0.0;
    full->finish(R, z, rest_sq);
    // The Coulomb parameters a viscous fit leaves out stay 0; the offsets (kCoulomb, kOffset) are
    // free extra unknowns after π, started and pinned by the prior at 0.
    std::vector<bool> zero(static_cast<std::size_t>(4 * N), false);
    for (int i = 0; i < N && settings.friction == FrictionFit::kViscous; ++i)
      zero[static_cast<std::size_t>(2 * N + i)] = zero[static_cast<std::size_t>(3 * N + i)] = true;
    const int extra = fc.offsets ? N : 0;
    Eigen::VectorXd start = Eigen::VectorXd::Zero(kFull + extra);
    start.head(kFull) = pi_nominal;
    if (settings.friction == FrictionFit::kViscous) start.segment(12 * N, 2 * N).setZero();
    const detail::ConsistentFit c = detail::fit_consistent(R, z, rest_sq, full->rows(), N, start, start,
                                                           settings.prior_weight, zero, extra,
                                                           settings.friction == FrictionFit::kCoulomb);
    full.reset();
    r.consistent = true;
    if (fc.offsets) r.offset = c.parameters.tail(N);
    const Eigen::VectorXd pi_consistent = c.parameters.head(kFull);
    r.consistent_estimate = r.base.full_to_base * pi_consistent;
    r.consistent_shift = (r.consistent_estimate - r.estimate).cwiseQuotient(r.std_dev);
    r.consistent_residual_rms = c.residual_rms;
    r.consistent_report = c.solver_report;
    r.consistent_iterations = c.iterations;
    r.consistent_initial_cost = c.initial_cost;
    r.consistent_final_cost = c.final_cost;
    r.model = nominal.with_parameters(typename Chain::Parameters(pi_consistent));
  }
  {
    const Eigen::VectorXd pi_model = r.model.parameters();
    r.physically_consistent = detail::nonphysical_links(pi_model, N).empty() && detail::drives_nonnegative(pi_model, N);
  }

}

//! r.validation_rms_torque: the RMS per joint of the measured τ of r.validation minus what
//! the identified model's base parameters predict; r.nominal_validation_rms_torque: minus what
//! `nominal` itself predicts (its inverse dynamics).
template <class Chain>
void validate(const Chain& nominal, ChainIdentification<Chain>& r) {
  constexpr int N = Chain::kDof;
  using V = Vector<double, N>;
  const int P = r.base.rank;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(N), nominal_sum = Eigen::VectorXd::Zero(N);
  for (std::size_t k = 0; k < r.validation.size(); ++k) {
    const V &q = r.validation.q[k], &qd = r.validation.qd[k], &qdd = r.validation.qdd[k];
    const auto Y = nominal.template regressor<double>(q, qd, qdd);
    V predicted = V::Zero();
    for (int c = 0; c < P; ++c)
      predicted += Y.col(r.base.columns[static_cast<std::size_t>(c)]) * r.model_base_parameters()(c);
    if (r.offset.size() == N) predicted += r.offset;
    sum += (r.validation.tau[k] - predicted).cwiseAbs2();
    nominal_sum += (r.validation.tau[k] - nominal.inverse_dynamics(q, qd, qdd)).cwiseAbs2();
  }
  r.validation_rms_torque = (sum / static_cast<double>(r.validation.size())).cwiseSqrt();
  r.nominal_validation_rms_torque = (nominal_sum / static_cast<double>(r.validation.size())).cwiseSqrt();
}

}  // namespace chain_identification_detail

//! Identifies `plant` (the true robot, payload included) starting from `nominal` (the
//! model a controller has; the same kinematics and drives): see the header's comment.
//! Errors: settings that describe no run, a plant with other kinematics than the nominal
//! model, or too few samples for the base parameters (robotune::Error naming the counts and
//! identification.duration / simulation.step); a diverged excitation run, rank-deficient
//! data or a Ceres failure are NumericalFailure.
template <class Chain>
ChainIdentification<Chain> identify_chain(const Chain& plant, const Chain& nominal,
                                          const ChainIdentificationSettings& given) {
  constexpr int N = Chain::kDof;
  static_assert(N > 0, "identify_chain: a fixed-size chain (SerialChain<double, N>)");
  using V = Vector<double, N>;
  namespace detail = chain_identification_detail;
  const auto start = std::chrono::steady_clock::now();
  ChainIdentificationSettings settings = given;  // filter_cutoff chosen below when it is 0
  detail::check_settings(settings);
  const Eigen::VectorXd sigma_q = detail::per_joint(settings.noise_q, N, 1e-6, "identification.noise_q");
  const Eigen::VectorXd sigma_tau = detail::per_joint(settings.noise_tau, N, 0.05, "identification.noise_tau");
  ChainIdentification<Chain> r;
  r.base = compute_base_parameters(nominal);
  const int P = r.base.rank;
  {  // the same kinematics and drives: the same regressor at a state off every symmetry
    V q, qd, qdd;
    for (int i = 0; i < N; ++i) {
      q(i) = 0.3 + 0.1 * i;
      qd(i) = 0.7 - 0.2 * i;
      qdd(i) = 1.1 + 0.3 * i;
    }
    const auto Yp = plant.template regressor<double>(q, qd, qdd);
    const auto Yn = nominal.template regressor<double>(q, qd, qdd);
    if (!((Yp - Yn).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + Yn.cwiseAbs().maxCoeff())))
      throw Error("identify_chain: the plant and the nominal model differ in kinematics or drives "
                  "(their regressors differ); only the inertial and friction parameters may differ");
  }
  const Eigen::VectorXd pi_plant = plant.parameters();
  r.truth = r.base.full_to_base * pi_plant;

  const int nodes = step_count(settings.duration, settings.step, "identification.duration") + 1;
  if (static_cast<std::size_t>(nodes) > detail::kMaxSamples) {
    std::ostringstream s;
    s << "identification.duration = " << settings.duration << " s at simulation.step = " << settings.step
      << " s gives " << nodes << " samples, more than the " << detail::kMaxSamples
      << " one fit takes (the weighted regressor is samples x " << N << " x " << P << " doubles, held twice)";
    throw Error(s.str());
  }
  if (settings.excitation) {
    const FourierExcitationCoefficients& x = *settings.excitation;
    if (x.joints() != N)
      throw Error("identification.excitation_file: an excitation of " + std::to_string(x.joints()) +
                  " joints for a robot of " + std::to_string(N));
    std::vector<V> a(static_cast<std::size_t>(x.harmonics())), b(a.size());
    for (int l = 0; l < x.harmonics(); ++l) {
      a[static_cast<std::size_t>(l)] = x.sine.row(l).transpose();
      b[static_cast<std::size_t>(l)] = x.cosine.row(l).transpose();
    }
    r.excitation = ChainFourierExcitation<N>(x.period, x.centre, std::move(a), std::move(b));
  } else {
    r.excitation = design_chain_excitation(nominal, settings.period, settings.harmonics, settings.seed,
                                           settings.range_fraction, settings.effort_fraction);
  }
  // The second trajectory, never fitted, validates (excitation and noise seed + 1000).
  r.validation_excitation = design_chain_excitation(nominal, settings.period, settings.harmonics, settings.seed + 1000u,
                                                    settings.range_fraction, settings.effort_fraction);
  if (!(settings.filter_cutoff > 0.0)) {
    // The highest harmonic of the two excitations, the largest |B_ji| along them (every
    // 10 ms of a period).
    double bandwidth = 0.0;
    Eigen::MatrixXd inertia = Eigen::MatrixXd::Zero(N, N);
    for (const ChainFourierExcitation<N>* x : {&r.excitation, &r.validation_excitation}) {
      bandwidth = std::max(bandwidth, x->harmonics() / x->period());
      const int points = std::max(10, static_cast<int>(std::ceil(x->period() / 0.01)));
      for (int k = 0; k < points; ++k) {
        const PathSample<N> p = x->evaluate(x->period() * k / points);
        inertia = inertia.cwiseMax(Eigen::MatrixXd(nominal.template inertia_matrix<double>(p.position).cwiseAbs()));
      }
    }
    settings.filter_cutoff = detail::generated_data_cutoff(bandwidth, settings.step, sigma_q, sigma_tau, inertia);
  }
  r.filter_cutoff = (sigma_q.array() > 0.0).any() ? settings.filter_cutoff : 0.0;
  r.raw_data = simulate_chain_raw_log(plant, nominal, r.excitation, settings.duration, settings, settings.seed);
  r.data = estimate_chain_log(r.raw_data, settings);
  const std::size_t need = static_cast<std::size_t>((2 * P + N - 1) / N);  // twice as many equations as unknowns
  const bool noisy_q = (sigma_q.array() > 0.0).any();
  auto dropped_text = [&]() {
    std::ostringstream s;
    if (noisy_q)
      s << "the derivative filter drops 2 / cutoff = " << 2.0 / settings.filter_cutoff
        << " s at each end (identification.filter_cutoff = " << settings.filter_cutoff << " Hz"
        << (given.filter_cutoff > 0.0 ? "" : ", chosen from the excitation and the noise") << ")";
    else
      s << "the five-point difference of the logged velocity drops 2 samples at each end";
    return s.str();
  };
  if (r.data.size() < need) {
    std::ostringstream s;
    s << "identification.duration = " << settings.duration << " s at simulation.step = " << settings.step
      << " s gives " << r.data.size() << " usable samples (" << dropped_text() << "), " << r.data.size() * N
      << " equations for " << P << " base parameters; at least " << need << " samples (" << 2 * P
      << " equations) are needed";
    throw Error(s.str());
  }
  detail::fit_samples(nominal, settings, sigma_tau, r);
  r.relative_error.resize(P);
  for (int i = 0; i < P; ++i)
    r.relative_error(i) = r.truth(i) != 0.0 ? (r.estimate(i) - r.truth(i)) / std::abs(r.truth(i))
                                            : r.estimate(i) - r.truth(i);

  // Validation on the second trajectory: measured τ against Y_b β̂.
  r.validation = simulate_chain_identification_log(plant, nominal, r.validation_excitation,
                                                   settings.validation_duration, settings, settings.seed + 1000u);
  if (r.validation.size() == 0) {
    std::ostringstream s;
    s << "identification.validation_duration = " << settings.validation_duration << " s at simulation.step = "
      << settings.step << " s leaves no usable sample (" << dropped_text() << ")";
    throw Error(s.str());
  }
  detail::validate(nominal, r);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace chain_identification_detail {

//! The samples of differentiated segments, in order, as one log of fixed-size vectors.
template <int N>
ChainIdentificationLog<N> samples_of(const std::vector<DifferentiatedSegment>& segments) {
  ChainIdentificationLog<N> out;
  out.filtered = true;
  for (const DifferentiatedSegment& g : segments)
    for (std::size_t k = 0; k < g.size(); ++k) {
      const Eigen::Index r = static_cast<Eigen::Index>(k);
      out.t.push_back(g.t[k]);
      out.q.push_back(g.q.row(r).transpose());
      out.qd.push_back(g.qd.row(r).transpose());
      out.qdd.push_back(g.qdd.row(r).transpose());
      out.tau.push_back(g.tau.row(r).transpose());
    }
  return out;
}

}  // namespace chain_identification_detail

//! Identifies the robot that recorded `log` (in SI units, load_joint_log), starting from
//! `nominal`: the log is split into the fitted part and, unless `validation_log` is given,
//! a held-out contiguous block at its end (validation_fraction of its recorded time, pauses
//! not counted); each part is
//! split at gaps, put on a uniform grid and differentiated by itself (joint_log.hpp), then
//! fitted as `identify_chain` fits generated data (settings: noise_tau weights the joints,
//! loss, consistent, prior_weight). The validation RMS is the measured torque of the
//! held-out samples minus the identified model's prediction. A fit longer than kMaxSamples
//! is thinned to every k-th sample (after differentiation). Errors name the log, the key
//! and the counts: a joint count other than the chain's, a validation share outside
//! (0, 0.9], a cutoff at or above 0.45 of the sampling rate, too few samples.
template <class Chain>
ChainIdentification<Chain> identify_chain_from_log(const Chain& nominal, const JointLog& log,
                                                   const JointLog* validation_log, const ChainLogSettings& ls,
                                                   const ChainIdentificationSettings& settings) {
  constexpr int N = Chain::kDof;
  static_assert(N > 0, "identify_chain_from_log: a fixed-size chain (SerialChain<double, N>)");
  namespace detail = chain_identification_detail;
  const auto start = std::chrono::steady_clock::now();
  auto number = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  for (const JointLog* l : {&log, validation_log})
    if (l && l->q.cols() != N)
      throw Error(l->source + ": the log has " + std::to_string(l->q.cols()) + " joints, the robot " + std::to_string(N));
  if (!validation_log && !(ls.validation_fraction > 0.0 && ls.validation_fraction <= 0.9))
    throw Error("identification.validation_fraction = " + number(ls.validation_fraction) +
                ": the held-out share of the log must lie in (0, 0.9]");
  if (!(ls.cutoff >= 0.0) || !std::isfinite(ls.cutoff))
    throw Error("identification.filter_cutoff = " + number(ls.cutoff) +
                " Hz: must be finite and >= 0 (0 or not given: chosen from the log's spectrum)");
  const Eigen::VectorXd sigma_tau = detail::per_joint(settings.noise_tau, N, 0.05, "identification.noise_tau");
  ChainIdentification<Chain> r;
  r.from_log = true;
  r.base = compute_base_parameters(nominal);
  const int P = r.base.rank;
  ChainLogReport& info = r.log;
  info.source = log.source;
  info.validation_source = validation_log ? validation_log->source : log.source;
  info.derivatives = ls.derivatives;
  const double inf = std::numeric_limits<double>::infinity();
  const double split = validation_log ? inf : recorded_time_split(log, ls.validation_fraction);
  info.split_time = validation_log ? 0.0 : split;
  JointLogLayout fit_layout, val_layout;
  const std::vector<JointLogSegment> fit_segments = uniform_segments(log, -inf, split, &fit_layout);
  const std::vector<JointLogSegment> val_segments =
      validation_log ? uniform_segments(*validation_log, -inf, inf, &val_layout) : uniform_segments(log, split, inf, &val_layout);
  info.step = fit_layout.step;
  info.gaps = fit_layout.gaps + val_layout.gaps;
  info.longest_gap = std::max(fit_layout.longest_gap, val_layout.longest_gap);
  info.resampled = fit_layout.resampled || val_layout.resampled;
  info.fit_segments = static_cast<int>(fit_segments.size());
  info.validation_segments = static_cast<int>(val_segments.size());
  for (const auto& g : fit_segments) info.fit_seconds += static_cast<double>(g.size()) * g.step;
  for (const auto& g : val_segments) info.validation_seconds += static_cast<double>(g.size()) * g.step;
  if (fit_segments.empty()) throw Error(log.source + ": no sample before the held-out block");
  if (val_segments.empty()) throw Error(info.validation_source + ": no sample to validate on");
  if (ls.cutoff > 0.0) {
    info.cutoff = ls.cutoff;
  } else {
    const std::vector<JointLogSegment> bridged = uniform_segments(log, -inf, split, nullptr, kSpectrumBridge);
    const auto longest = std::max_element(bridged.begin(), bridged.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });
    info.cutoff = cutoff_from_spectrum(*longest);
    info.cutoff_from_spectrum = true;
  }
  r.filter_cutoff = info.cutoff;
  const JointLog& val_log = validation_log ? *validation_log : log;
  for (const auto& [h, checked] : {std::pair<double, const JointLog*>{fit_layout.step, &log},
                                    std::pair<double, const JointLog*>{val_layout.step, &val_log}}) {
    const double raw_step = h / checked->time_scale;
    if (1.0 / h > 1.01 * kMostPlausibleRate) {  // often a time in s read as ms (or ms as µs)
      const std::string hint = time_unit_hint(raw_step, checked->time_scale);
      throw Error(checked->source + ": sampled every " + number(h) + " s (" + number(1.0 / h) +
                  " Hz), faster than a robot's joint log is recorded (" + number(kMostPlausibleRate) +
                  " Hz at most)" + (hint.empty() ? std::string() : "; " + hint));
    }
    if (info.cutoff >= 0.45 / h) {
      if (ls.cutoff > 0.0)
        throw Error("identification.filter_cutoff = " + number(info.cutoff) + " Hz: at or above 0.45 of the log's rate " +
                    number(1.0 / h) + " Hz");
      // A chosen cutoff is at least 1 Hz: the log is sampled too coarsely, often a time in ms
      // (or µs, ns) read as seconds. The hint names the units of t that give a plausible rate.
      const std::string hint = time_unit_hint(raw_step, checked->time_scale);
      throw Error(checked->source + ": sampled every " + number(h) + " s (" + number(1.0 / h) +
                  " Hz), too coarse to differentiate: the cutoff chosen from the fitted log's spectrum, " +
                  number(info.cutoff) + " Hz (never below 1 Hz), must stay below 0.45 of the rate" +
                  (hint.empty() ? std::string() : "; " + hint));
    }
  }
  std::vector<DifferentiatedSegment> fit_d, val_d;
  for (const auto& g : fit_segments) fit_d.push_back(differentiate(g, ls.derivatives, info.cutoff));
  for (const auto& g : val_segments) val_d.push_back(differentiate(g, ls.derivatives, info.cutoff));
  r.data = detail::samples_of<N>(fit_d);
  r.validation = detail::samples_of<N>(val_d);
  const std::size_t need = static_cast<std::size_t>((2 * P + N - 1) / N);
  auto dropped = [&](const std::vector<JointLogSegment>& segs) {
    std::ostringstream s;
    s << segs.size() << " segment(s) of " << (segs.empty() ? 0.0 : segs.front().step) << " s steps; the "
      << choice_name(ls.derivatives) << " drops "
      << derivative_trim(ls.derivatives, segs.empty() ? 1.0 : segs.front().step, info.cutoff)
      << " samples at each end of each (cutoff " << info.cutoff << " Hz)";
    return s.str();
  };
  if (r.data.size() < need) {
    std::ostringstream s;
    s << log.source << ": " << r.data.size() << " usable samples to fit (" << dropped(fit_segments) << "), "
      << r.data.size() * N << " equations for " << P << " base parameters; at least " << need << " samples ("
      << 2 * P << " equations) are needed";
    throw Error(s.str());
  }
  if (r.validation.size() == 0)
    throw Error(info.validation_source + ": no usable sample to validate on (" + dropped(val_segments) + "); " +
                (validation_log ? std::string("a longer validation log (check its --units too: they apply to both logs)")
                                : std::string("a longer log or a larger identification.validation_fraction")));
  if (r.data.size() > detail::kMaxSamples) {  // thin to every k-th sample
    const std::size_t k = (r.data.size() + detail::kMaxSamples - 1) / detail::kMaxSamples;
    ChainIdentificationLog<N> thin;
    thin.filtered = true;
    for (std::size_t i = 0; i < r.data.size(); i += k) {
      thin.t.push_back(r.data.t[i]);
      thin.q.push_back(r.data.q[i]);
      thin.qd.push_back(r.data.qd[i]);
      thin.qdd.push_back(r.data.qdd[i]);
      thin.tau.push_back(r.data.tau[i]);
    }
    r.data = std::move(thin);
  }
  detail::fit_samples(nominal, settings, sigma_tau, r);
  detail::validate(nominal, r);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace robotune
