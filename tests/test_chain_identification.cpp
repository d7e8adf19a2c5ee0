// Identification of any serial chain (identify_chain) on the UR5 and the Panda: the truth
// recovered from a noise-free log (q̈ estimated from the log, never from the model), the
// identified model's inverse dynamics against the plant's, Ceres from zero against QR, the
// validation error against the torque noise it must reduce to, the standard deviations
// against the actual errors, the excitation against the limits, and the errors of short
// logs and mismatched inputs.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/error.hpp"
#include "robotune/identification/chain_identification.hpp"
#include "robotune/identification/data_log.hpp"
#include "robotune/identification/excitation_design.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"
#include "support/dh_drives.hpp"
#include "support/nominal_rms.hpp"

namespace robotune {
namespace {

using Ur5 = SerialChain<double, 6>;
using Panda = SerialChain<double, 7>;

template <class Chain>
Chain nominal_chain(const char* file) {
  return Chain(testing::dh_with_drives(file));
}

// The plant: the nominal chain with a 3 kg payload 5 cm out along the tool's z axis that
// the nominal model does not know.
template <class Chain>
Chain plant_of(const Chain& nominal) {
  return nominal.with_payload(3.0, Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Matrix3d::Identity() * 0.01);
}

template <int N>
ChainIdentificationSettings noise_free() {
  ChainIdentificationSettings s;
  s.noise_q = Eigen::VectorXd::Zero(N);
  s.noise_tau = Eigen::VectorXd::Zero(N);
  return s;
}

// One identification per case and test process (each takes about half a second; CTest
// runs every test in its own process, so each test below needs as few as it can).
const ChainIdentification<Ur5>& ur5_clean() {
  static const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  static const ChainIdentification<Ur5> r = identify_chain(plant_of(nominal), nominal, noise_free<6>());
  return r;
}

// Whether β_i of a noise-free run would be well excited under torque noise σ (std dev
// below 10 % of |β_i|): the run's std devs are σ̂ √((WᵀW)⁻¹_ii) with unit weights and σ̂² =
// ‖r‖² / (rows − P), so under noise σ they would be σ / σ̂ times larger.
bool well_excited_at(const ChainIdentification<Ur5>& clean, int i, double sigma) {
  const double rows = static_cast<double>(clean.samples) * 6.0;
  const double s_hat = clean.residual_rms * std::sqrt(rows / (rows - clean.base.rank));
  return clean.std_dev(i) * sigma / s_hat < 0.1 * std::abs(clean.truth(i));
}

// The five-point difference of the logged q̇ has error h⁴ q⁽⁶⁾/30 and RK4's trajectory is
// fourth order too, so the log's torques are consistent with its states to O(h⁴) (observed:
// weighted residual RMS 3e-9 N m at h = 1 ms). A base parameter whose torque share is
// below that floor (a 6e-8 kg m² product of inertia moves 1e-7 N m) cannot come out to 1e-6
// of itself: "well excited" means here well excited under the default torque noise of
// 0.05 N m (32 of 58, as in the noisy run of the tests below). On those the observed
// largest relative error is 7.4e-8; 1e-6 is the brief's bound. The three-point difference
// of the SCARA's pipeline (error h² q⁽⁴⁾/6) fails it (see the next test).
//
// Y π̂ = Y_b F π̂ = Y_b β̂ for every state, so the identified model's inverse dynamics is
// the plant's wherever β̂ = β: on random states (not the excitation's) to 1e-8 of the
// torque scale (observed 5.5e-9, the O(h⁴) floor: 3.4e-10 at h = 0.5 ms). The nominal
// model misses the payload by 0.87 of the torque scale.
//
// Ceres starts from β = 0: its initial cost is ½ Σ ‖y_k‖² = ½ Σ_k Σ_j τ_kj² (unit weights
// without torque noise), computed here from the log. It must reach the QR solution of the
// same linear problem: to 1e-9 relative (observed 1e-13), and each parameter to 1e-2 of
// its std dev (observed 3.7e-4).
TEST(ChainIdentification, NoiseFreeLogRecoversTheBaseParametersAndThePlantsInverseDynamics) {
  const ChainIdentification<Ur5>& r = ur5_clean();
  EXPECT_EQ(r.base.rank, 58);  // UR5 with armature-only rotors and Coulomb ± columns
  int checked = 0;
  for (int i = 0; i < r.base.rank; ++i) {
    if (!well_excited_at(r, i, 0.05)) continue;
    ++checked;
    EXPECT_LT(std::abs(r.relative_error(i)), 1e-6) << r.base.names[static_cast<std::size_t>(i)];
  }
  EXPECT_GE(checked, 25);
  // The truth is F π_plant; the nominal model's base parameters differ from it (the
  // payload), so an estimate that returned them would fail above.
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  const Ur5 plant = plant_of(nominal);
  EXPECT_GT((r.base.full_to_base * Eigen::VectorXd(nominal.parameters()) - r.truth).cwiseAbs().maxCoeff(), 0.1);

  // F π̂ = β̂ to round-off (F has full row rank, F F⁺ = I).
  const Eigen::VectorXd beta_model = r.base.full_to_base * Eigen::VectorXd(r.model.parameters());
  EXPECT_LT((beta_model - r.estimate).norm(), 1e-12 * r.estimate.norm());
  std::mt19937 rng(1306);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0, nominal_gap = 0.0;
  for (int k = 0; k < 50; ++k) {
    Vector<double, 6> q, qd, qdd;
    for (int i = 0; i < 6; ++i) {
      q(i) = 3.0 * u(rng);
      qd(i) = 2.0 * u(rng);
      qdd(i) = 5.0 * u(rng);
    }
    const Vector<double, 6> tau = plant.inverse_dynamics(q, qd, qdd);
    const double scale = std::max(1.0, tau.cwiseAbs().maxCoeff());
    worst = std::max(worst, (r.model.inverse_dynamics(q, qd, qdd) - tau).cwiseAbs().maxCoeff() / scale);
    nominal_gap = std::max(nominal_gap, (nominal.inverse_dynamics(q, qd, qdd) - tau).cwiseAbs().maxCoeff() / scale);
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(nominal_gap, 0.1);
  EXPECT_EQ(r.model.joint_limits().effort[1], nominal.joint_limits().effort[1]);  // the nominal chain's limits

  double half_y2 = 0.0;
  for (const auto& tau : r.data.tau) half_y2 += 0.5 * tau.squaredNorm();
  EXPECT_NEAR(r.solver_initial_cost, half_y2, 1e-10 * half_y2);
  EXPECT_LT(r.solver_final_cost, 1e-15 * r.solver_initial_cost);  // round-off: observed 1e-20 of it
  EXPECT_GT(r.solver_iterations, 1);
  EXPECT_LT((r.estimate - r.baseline).norm(), 1e-9 * r.baseline.norm());
  double off = 0.0;
  for (int i = 0; i < r.base.rank; ++i) off = std::max(off, std::abs(r.estimate(i) - r.baseline(i)) / r.std_dev(i));
  EXPECT_LT(off, 1e-2);
}

// The errors of the noise-free fit are truncation errors of order four in the step: at
// h = 2 ms they are 16 times those at 1 ms (observed 16.2; 16.1 from 1 ms to 0.5 ms).
// [12, 20] leaves room for the next order and excludes the 4 of a second-order q̈ (the
// SCARA's three-point difference gives 3.9).
TEST(ChainIdentification, NoiseFreeErrorIsFourthOrderInTheStep) {
  const ChainIdentification<Ur5>& fine = ur5_clean();
  ChainIdentificationSettings s = noise_free<6>();
  s.step = 2e-3;
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  const ChainIdentification<Ur5> coarse = identify_chain(plant_of(nominal), nominal, s);
  double e_fine = 0.0, e_coarse = 0.0;
  for (int i = 0; i < fine.base.rank; ++i)
    if (well_excited_at(fine, i, 0.05)) {
      e_fine = std::max(e_fine, std::abs(fine.relative_error(i)));
      e_coarse = std::max(e_coarse, std::abs(coarse.relative_error(i)));
    }
  EXPECT_GT(e_coarse / e_fine, 12.0) << e_coarse << " " << e_fine;
  EXPECT_LT(e_coarse / e_fine, 20.0) << e_coarse << " " << e_fine;
  EXPECT_GT(coarse.residual_rms / fine.residual_rms, 12.0);
  EXPECT_LT(coarse.residual_rms / fine.residual_rms, 20.0);
}

// With the default noise (σ_q = 1e-6 rad, σ_τ = 0.05 N m) the validation RMS of measured τ
// minus Y_b β̂ on a second trajectory is σ_τ plus the prediction error:
//   E[rms²] = σ² + mean_k ‖Y_b,k (β̂ − β)‖²_j + (q̂̈ noise · B)²,
// where the parameter term is σ² P / samples ≈ 0.0074 σ² on a trajectory like the fitted
// one (more where the second trajectory moves what the first excites poorly), and the
// filtered encoder noise adds about (2π f_c)² σ_q √ν ≈ 3e-3 rad/s² of q̈ noise (ν ≈ 0.03
// the filter's noise-variance ratio), ≈ 3e-3 N m. An RMS over 3801 samples of N(0, σ²) has
// a relative spread 1/√(2 · 3801) = 1.1 %: 0.8 σ is 18 spreads below σ (only a fit of the
// validation noise itself could go there), and 1.5 σ allows a prediction error of
// √(1.5² − 1) σ = 1.1 σ. Observed 0.994 σ to 1.031 σ on both arms. The nominal model (no
// payload) misses by far more.
template <class Chain>
void expect_validation_at_the_noise(const ChainIdentification<Chain>& r, const Chain& nominal) {
  const double sigma = 0.05;
  const Eigen::VectorXd nominal_rms = testing::nominal_rms_by_base_regressor(r, nominal);
  ASSERT_EQ(r.nominal_validation_rms_torque.size(), Chain::kDof);
  for (int j = 0; j < Chain::kDof; ++j) {
    EXPECT_GE(r.validation_rms_torque(j), 0.8 * sigma) << "joint " << j + 1;
    EXPECT_LE(r.validation_rms_torque(j), 1.5 * sigma) << "joint " << j + 1;
    // identify's own (the nominal model's inverse dynamics) against Y_b F π_nominal here
    EXPECT_NEAR(r.nominal_validation_rms_torque(j), nominal_rms(j), 1e-9 * (1.0 + nominal_rms(j))) << "joint " << j + 1;
  }
  EXPECT_GT(nominal_rms.maxCoeff(), 10.0 * sigma);
}

// The standard deviations from (WᵀW)⁻¹ σ̂² against the actual errors β̂ − β: for Gaussian
// errors z_i = (β̂_i − β_i) / σ_i is N(0, 1), so the RMS of z over P ≈ 60 parameters is 1
// with a spread √(1/(2P)) ≈ 0.09: [0.5, 1.5] is 5 spreads each way (observed 0.81 UR5,
// 1.18 Panda). A well-excited parameter (σ_i < 10 % of |β̂_i|) is off by less than 5 σ_i
// (P(|z| > 5) = 6e-7; observed at most 2.2 UR5, 2.9 Panda), so its relative error is
// below about 0.5 (observed 0.03 UR5, 0.15 Panda). Filtering τ like q (the SCARA's path:
// the Coulomb columns then jump where the filtered τ ramps) fails this test (|z| up to 40)
// and the validation band above (up to 6.5 σ).
template <class Chain>
void expect_errors_within_their_std_dev(const ChainIdentification<Chain>& r) {
  double z2 = 0.0;
  for (int i = 0; i < r.base.rank; ++i) {
    const double z = (r.estimate(i) - r.truth(i)) / r.std_dev(i);
    z2 += z * z;
    if (r.well_excited(i)) {
      EXPECT_LT(std::abs(z), 5.0) << r.base.names[static_cast<std::size_t>(i)];
      EXPECT_LT(std::abs(r.relative_error(i)), 0.55) << r.base.names[static_cast<std::size_t>(i)];
    }
  }
  const double rms_z = std::sqrt(z2 / r.base.rank);
  EXPECT_GT(rms_z, 0.5);
  EXPECT_LT(rms_z, 1.5);
  EXPECT_GE(r.base.rank - static_cast<int>(r.poorly_excited.size()), 25);
}

// Ceres from β = 0 with noise: its initial cost is ½ Σ_k Σ_j (τ_kj / σ)², its final cost
// ½ · rows within 5 % (unit-variance weighted residuals), and it reaches QR's solution to
// 1e-9 relative (observed 1e-13).
TEST(ChainIdentification, DefaultNoiseOnTheUr5ValidatesAtTheNoiseWithErrorsWithinTheirStdDev) {
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  const ChainIdentification<Ur5> r = identify_chain(plant_of(nominal), nominal, ChainIdentificationSettings{});
  expect_validation_at_the_noise(r, nominal);
  expect_errors_within_their_std_dev(r);
  double half_y2 = 0.0;
  for (const auto& tau : r.data.tau) half_y2 += 0.5 * (tau / 0.05).squaredNorm();
  EXPECT_NEAR(r.solver_initial_cost, half_y2, 1e-10 * half_y2);
  const double rows = static_cast<double>(r.data.size() * 6);
  EXPECT_NEAR(r.solver_final_cost, 0.5 * rows, 0.05 * 0.5 * rows);
  EXPECT_LT((r.estimate - r.baseline).norm(), 1e-9 * r.baseline.norm());
  EXPECT_NE(r.brief_report().find("58 base parameters"), std::string::npos) << r.brief_report();
}

TEST(ChainIdentification, DefaultNoiseOnThePandaValidatesAtTheNoiseWithErrorsWithinTheirStdDev) {
  const Panda nominal = nominal_chain<Panda>("panda.yaml");
  const ChainIdentification<Panda> r = identify_chain(plant_of(nominal), nominal, ChainIdentificationSettings{});
  EXPECT_EQ(r.base.rank, 69);
  expect_validation_at_the_noise(r, nominal);
  expect_errors_within_their_std_dev(r);
}

// On a grid 10 times finer than the design's (10 000 points a period): |q − c| within
// range_fraction of the half range (±π about 0 where a limit is infinite), |q̇| within
// range_fraction of the velocity limit — the design bounds what a peak adds between its
// grid points, so these hold with no tolerance — and the nominal torque below
// effort_fraction · effort (the design keeps 1 % margin on its grid). The motion uses its
// allowance: some joint's ratio is above 0.98 of its bound (the binding one), and with
// `every_joint`, each joint has one ratio above 0.9 (observed with the default fractions).
template <class Chain>
void expect_excitation_inside_the_limits(const Chain& nominal, double range_fraction, double effort_fraction,
                                         bool every_joint) {
  constexpr int N = Chain::kDof;
  const auto ex = design_chain_excitation(nominal, 4.0, 3, 7, range_fraction, effort_fraction);
  const auto& lim = nominal.joint_limits();
  Vector<double, N> peak_q = Vector<double, N>::Zero(), peak_qd = peak_q, peak_tau = peak_q;
  double binding = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const PathSample<N> s = ex.evaluate(4.0 * k / 10000.0);
    peak_q = peak_q.cwiseMax((s.position - ex.centre()).cwiseAbs());
    peak_qd = peak_qd.cwiseMax(s.velocity.cwiseAbs());
    peak_tau = peak_tau.cwiseMax(nominal.inverse_dynamics(s.position, s.velocity, s.acceleration).cwiseAbs());
  }
  for (int i = 0; i < N; ++i) {
    // Both limits finite or both infinite in these robots.
    const bool finite = std::isfinite(lim.lower[i]) && std::isfinite(lim.upper[i]);
    const double lo = finite ? lim.lower[i] : -kPi, hi = finite ? lim.upper[i] : kPi;
    EXPECT_NEAR(ex.centre()(i), 0.5 * (lo + hi), 1e-15) << i;
    const double q_ratio = peak_q(i) / (0.5 * (hi - lo) * range_fraction);
    const double v_ratio = std::isfinite(lim.velocity[i]) ? peak_qd(i) / (range_fraction * lim.velocity[i]) : 0.0;
    const double t_ratio = std::isfinite(lim.effort[i]) ? peak_tau(i) / (effort_fraction * lim.effort[i]) : 0.0;
    EXPECT_LE(q_ratio, 1.0) << i;
    EXPECT_LE(v_ratio, 1.0) << i;
    EXPECT_LE(t_ratio, 1.0) << i;
    const double used = std::max({q_ratio, v_ratio, t_ratio});
    if (every_joint) EXPECT_GT(used, 0.9) << i << ": " << q_ratio << " " << v_ratio << " " << t_ratio;
    binding = std::max(binding, used);
  }
  EXPECT_GT(binding, 0.98);
}

// The q̈ noise that white encoder noise leaves after the filter and the second difference:
// the frequency-response integral against the filter itself run on 2¹⁷ samples of Gaussian
// noise (about 1300 to 13000 independent stretches: the RMS within 5 %), at 1 kHz and 500 Hz.
TEST(ChainIdentification, TheFiltersAccelerationNoiseGainIsThatOfTheFilterItself) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> noise(1u << 17);
  for (double& v : noise) v = normal(rng);
  for (double h : {1e-3, 2e-3})
    for (double cutoff : {5.0, 10.0, 20.0, 50.0}) {
      const std::vector<double> f = zero_phase_lowpass(noise, cutoff, 1.0 / h);
      double sum = 0.0;
      int count = 0;
      for (std::size_t k = 2000; k + 2000 < f.size(); ++k, ++count) {
        const double qdd = (f[k + 1] - 2.0 * f[k] + f[k - 1]) / (h * h);
        sum += qdd * qdd;
      }
      const double measured = std::sqrt(sum / count), gain = chain_identification_detail::acceleration_noise_gain(cutoff, h);
      EXPECT_NEAR(gain, measured, 0.05 * measured) << "h " << h << ", cutoff " << cutoff;
    }
}

// Generated data's cutoff: the highest one whose encoder noise adds kFilterNoiseShare of the
// torque noise on the worst joint (there the bound holds with equality), never below ten times
// the bandwidth nor above 0.2 / h; more encoder noise never raises it.
TEST(ChainIdentification, GeneratedDataChooseTheHighestCutoffTheEncoderNoiseAllows) {
  namespace d = chain_identification_detail;
  const double h = 1e-3, bandwidth = 0.75, share = d::kFilterNoiseShare;
  Eigen::MatrixXd B(2, 2);
  B << 3.0, 0.5, 0.5, 0.2;
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(2, 0.05);
  double previous = 1e9;
  for (double sq : {1e-8, 1e-7, 1e-6, 3e-6, 1e-5, 3e-5, 1e-4}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Constant(2, sq);
    const double f = d::generated_data_cutoff(bandwidth, h, q, tau, B);
    EXPECT_GE(f, 7.5) << sq;
    EXPECT_LE(f, 200.0) << sq;
    EXPECT_LE(f, previous) << sq;
    previous = f;
    const double worst = std::max(B.row(0).cwiseProduct(q.transpose()).norm(), B.row(1).cwiseProduct(q.transpose()).norm());
    const double added = worst * d::acceleration_noise_gain(f, h);
    if (f > 7.5 && f < 200.0) EXPECT_NEAR(added, share * 0.05, 5e-3 * share * 0.05) << sq;
    if (f == 7.5) EXPECT_GE(added, share * 0.05 * 0.999) << sq;
  }
  EXPECT_DOUBLE_EQ(d::generated_data_cutoff(bandwidth, h, Eigen::VectorXd::Constant(2, 1e-9), tau, B), 200.0);
  EXPECT_DOUBLE_EQ(d::generated_data_cutoff(bandwidth, h, Eigen::VectorXd::Constant(2, 1e-3), tau, B), 7.5);
  // A joint without torque noise allows no added noise: the lower end; without encoder noise
  // on the joints it couples to, no bound.
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(2, 1e-8);
  Eigen::VectorXd none = tau;
  none(0) = 0.0;
  EXPECT_GT(d::generated_data_cutoff(bandwidth, h, q, tau, B), 7.5);
  EXPECT_DOUBLE_EQ(d::generated_data_cutoff(bandwidth, h, q, none, B), 7.5);
  EXPECT_DOUBLE_EQ(d::generated_data_cutoff(bandwidth, h, Eigen::VectorXd::Zero(2), none, B), 200.0);
}

TEST(ChainIdentification, ExcitationStaysInsideTheJointVelocityAndEffortLimits) {
  expect_excitation_inside_the_limits(nominal_chain<Ur5>("ur5.yaml"), 0.7, 0.6, true);
  expect_excitation_inside_the_limits(nominal_chain<Panda>("panda.yaml"), 0.7, 0.6, true);
  // A tight effort share: the shoulder's gravity torque binds, all joints shrink together.
  expect_excitation_inside_the_limits(nominal_chain<Panda>("panda.yaml"), 0.5, 0.3, false);
  // No position or velocity limits: ±π about 0 bounds the motion.
  ChainDescription d = testing::dh_with_drives("ur5.yaml");
  for (JointDescription& j : d.joints) {
    j.lower = -JointLimits<6>::kInf;
    j.upper = JointLimits<6>::kInf;
    j.velocity_limit = JointLimits<6>::kInf;
  }
  expect_excitation_inside_the_limits(Ur5(d), 0.7, 0.6, true);
  // Only an upper limit: the motion stays in the 2π below it.
  d.joints[1].upper = 0.5;
  const Ur5 one_sided(d);
  const auto ex = design_chain_excitation(one_sided, 4.0, 3, 7);
  EXPECT_NEAR(ex.centre()(1), 0.5 - kPi, 1e-15);
  for (int k = 0; k < 10000; ++k) {
    const double q1 = ex.evaluate(4.0 * k / 10000.0).position(1);
    EXPECT_LE(q1, 0.5 - 0.3 * kPi);  // 0.7 of the half range π about the centre
    EXPECT_GE(q1, 0.5 - 1.7 * kPi);
  }
}

// A joint whose limits meet (lower = upper) cannot be moved: the default excitation and the
// optimized one both refuse it, naming the joint and its limits, rather than dividing by its
// zero range.
TEST(ChainIdentification, AJointWithoutRangeIsAnErrorNamingIt) {
  ChainDescription d = testing::dh_with_drives("ur5.yaml");
  d.joints[2].lower = d.joints[2].upper = 0.25;
  const std::string name = d.joints[2].name;
  auto message = [](const auto& design) {
    try {
      design();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string fixed_size = message([&] { design_chain_excitation(Ur5(d), 4.0, 3, 7); });
  ExcitationDesignSettings s;
  s.max_evaluations = 50;
  const std::string optimized = message([&] { design_optimal_excitation(SerialChain<double>(d), s); });
  for (const std::string& m : {fixed_size, optimized}) {
    EXPECT_NE(m.find("joint 3 ('" + name + "')"), std::string::npos) << m;
    EXPECT_NE(m.find("[0.25, 0.25] leave it no range"), std::string::npos) << m;
  }
}

// A log too short for the base parameters: the counts and the keys. Exact q: 0.01 s at
// 1 ms is 11 nodes, the five-point difference drops 2 at each end, 7 samples give 42
// equations; 58 base parameters need 116 (20 samples). Noisy q: the filter drops 2 / cutoff
// at each end (2 / 23 Hz = 0.087 s with the chosen cutoff) of a 0.1 s log, leaving nothing.
TEST(ChainIdentification, TooShortLogIsAnErrorWithTheCountsAndKeys) {
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  const Ur5 plant = plant_of(nominal);
  auto message = [&](const ChainIdentificationSettings& s) {
    try {
      identify_chain(plant, nominal, s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ChainIdentificationSettings s = noise_free<6>();
  s.duration = 0.01;
  const std::string exact = message(s);
  for (const char* part : {"identification.duration = 0.01 s", "simulation.step = 0.001 s", "gives 7 usable samples",
                           "42 equations for 58 base parameters", "at least 20 samples (116 equations)"})
    EXPECT_NE(exact.find(part), std::string::npos) << exact;
  ChainIdentificationSettings noisy;
  noisy.duration = 0.1;
  const std::string filtered = message(noisy);
  // The cutoff not given: chosen, and the message says so.
  for (const char* part : {"identification.duration = 0.1 s", "gives 0 usable samples", "identification.filter_cutoff = ",
                           " Hz, chosen from the excitation and the noise"})
    EXPECT_NE(filtered.find(part), std::string::npos) << filtered;
  ChainIdentificationSettings short_validation = noise_free<6>();
  short_validation.duration = 1.0;
  short_validation.validation_duration = 0.003;
  const std::string validation = message(short_validation);
  EXPECT_NE(validation.find("identification.validation_duration = 0.003 s"), std::string::npos) << validation;
}

// An excitation run that diverges (RK4 at h √K_P = 10, beyond its stability bound 2.8) is a
// numerical failure carrying the run's message; a log beyond the fit's size is refused before
// anything is simulated.
TEST(ChainIdentification, DivergedRunIsANumericalFailureAndAnOversizedLogAnError) {
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  ChainIdentificationSettings s;
  s.kp = 1e8;
  try {
    identify_chain(plant_of(nominal), nominal, s);
    ADD_FAILURE() << "no failure";
  } catch (const NumericalFailure& e) {
    EXPECT_NE(std::string(e.what()).find("identification: the excitation run diverged: diverged at t = "),
              std::string::npos)
        << e.what();
  }
  ChainIdentificationSettings huge;
  huge.duration = 200.0;
  try {
    identify_chain(plant_of(nominal), nominal, huge);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("identification.duration = 200 s at simulation.step = 0.001 s gives 200001 "
                                         "samples, more than the 100000"),
              std::string::npos)
        << e.what();
  }
}

TEST(ChainIdentification, MismatchedInputsAreErrorsNamingTheKey) {
  const Ur5 nominal = nominal_chain<Ur5>("ur5.yaml");
  ChainIdentificationSettings s;
  s.noise_tau = Eigen::VectorXd::Constant(4, 0.05);
  EXPECT_THROW(
      {
        try {
          identify_chain(plant_of(nominal), nominal, s);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("identification.noise_tau: 4 values given, the chain has 6 joints"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
  // A plant with other kinematics (a longer upper arm) is not this chain with a payload.
  ChainDescription d = testing::dh_with_drives("ur5.yaml");
  d.joints[2].origin_xyz *= 1.1;
  EXPECT_THROW(identify_chain(Ur5(d), nominal, ChainIdentificationSettings{}), Error);
}

}  // namespace
}  // namespace robotune
