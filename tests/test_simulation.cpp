// Closed-loop simulation against independent references: the exact-model error identity,
// the RK4 convergence order, the Dormand–Prince reference, the Lyapunov equation solved
// by hand, the robust term's definition, saturation and noise bookkeeping, exact (Jet)
// derivatives against finite differences, failure statuses, and a second, independent
// implementation of the whole seed scenario written from the spec alone (spec §2–§8).

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "robotune/control/controllers.hpp"
#include "robotune/control/lyapunov.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/simulation/problem_simulation.hpp"
#include "robotune/simulation/seed_scenario.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulator.hpp"
#include "support/spec_path.hpp"

namespace robotune {
namespace {

using Model = ScaraModel<double>;
using Mat4 = Matrix<double, 4>;

const SeedCase& find_case(const std::vector<SeedCase>& cases, const std::string& name) {
  for (const SeedCase& c : cases)
    if (c.name == name) return c;
  throw std::runtime_error("no seed case " + name);
}

double relative_difference(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// ------------------------------------------------------------------ 1. exact model

// With the exact model the closed loop is ë + K_D ė + K_P e = 0 from e(0) = ė(0) = 0, so
// the error stays at round-off whatever the integrator (the setpoints are sampled at the
// integrator's own stage times).
TEST(Simulation, InverseDynamicsOnTheExactModelTracksToRoundOff) {
  for (const SetpointSource source : {SetpointSource::kClik, SetpointSource::kIk}) {
    Problem problem = seed_problem();
    problem.controller.setpoints = source;
    SimulationSetup setup = make_simulation_setup(problem);
    setup.controller = ControllerType::kInverseDynamics;
    setup.controller_model = plant_model(problem);
    const SimulationResult<double, 4> r = run_simulation(setup, false);
    EXPECT_EQ(r.status, SimulationStatus::kOk) << choice_name(source) << ": " << r.brief_report();
    // 4000 steps of 1 ms: round-off of k·h (observed exactly 4.0).
    EXPECT_NEAR(r.end_time, 4.0, 1e-12) << choice_name(source);
    EXPECT_EQ(r.steps, 4000) << choice_name(source);
    // Round-off driving a stable linear error system: observed max 8.4e-12 rad (ik) and 0
    // (clik). 1e-8 is 1e4 below the 1.9e-2 m of the nominal-model case it must tell apart.
    for (int i = 0; i < 4; ++i)
      EXPECT_LT(r.metrics.max_abs_joint_error(i), 1e-8) << choice_name(source) << " joint " << i + 1;
    // The trajectory is not trivial: the controller does work against gravity and inertia
    // (observed peak 454 N on the quill; gravity alone is 15 kg · 9.81 = 147 N).
    EXPECT_GT(r.metrics.peak_torque(2), 100.0) << choice_name(source);
  }
}

// ------------------------------------------------------------------ 2. RK4 order

SimulationResult<double, 4> constant_setpoint_run(double h) {
  const Problem problem = seed_problem();
  const Model plant = plant_model(problem);
  ControllerGains<double, 4> gains;
  gains.kp = Vec4::Constant(100.0);
  gains.kd = Vec4::Constant(20.0);
  const InverseDynamicsController<Model, double> controller(nominal_model(problem), gains);
  const Vec4 q_ref(0.3, -0.8, 0.6, 0.5);
  const SetpointTable<4> table = timed_setpoint_table<4>({}, 0.3, h, [&](double) {
    return JointSetpoint<4>{q_ref, Vec4::Zero(), Vec4::Zero()};
  });
  SimulationSettings<4> settings;
  settings.saturate = false;
  settings.stop_at_joint_limit = false;
  settings.record_log = true;
  const Vec4 q0 = q_ref + Vec4(0.4, -0.3, 0.15, 0.5);
  return simulate_rk4<Model, InverseDynamicsController<Model, double>, double>(
      plant, controller, table, settings, q0, Vec4::Zero());
}

TEST(Simulation, Rk4ConvergesWithOrderFour) {
  const SimulationResult<double, 4> ref = constant_setpoint_run(0.0625e-3);
  ASSERT_EQ(ref.status, SimulationStatus::kOk);
  ASSERT_EQ(ref.log.size(), 4801u);
  const Vec4 q_ref = ref.log.back().q;
  std::vector<double> err;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    const SimulationResult<double, 4> r = constant_setpoint_run(h);
    ASSERT_EQ(r.status, SimulationStatus::kOk);
    ASSERT_NEAR(r.log.back().t, 0.3, 1e-12);  // round-off of k·h (observed exactly 0.3)
    err.push_back((r.log.back().q - q_ref).cwiseAbs().maxCoeff());
  }
  // The run is not trivially exact: the nominal model misses the payload, so the closed
  // loop is nonlinear and the state moves a lot. Observed err(1 ms) = 6.4e-12, above the
  // ~1e-14 round-off floor of the reference at h/16, so the ratios below are not noise.
  EXPECT_GT(err[2], 1e-12);
  for (std::size_t k = 0; k + 1 < err.size(); ++k) {
    const double ratio = err[k] / err[k + 1];
    // Fourth order: 2⁴ = 16 ± 4 (observed 16.28 and 16.55).
    EXPECT_NEAR(ratio, 16.0, 4.0) << "err(2h)/err(h) at step " << k << ": " << err[k] << " / "
                                  << err[k + 1];
  }
}

// ------------------------------------------------------------------ 3. RK4 vs dopri5

TEST(Simulation, Rk4AgreesWithDormandPrince) {
  const Problem problem = seed_problem();
  const SimulationSetup base = make_simulation_setup(problem);
  for (const ControllerType type : {ControllerType::kRobust, ControllerType::kInverseDynamics}) {
    SimulationSetup setup = base;
    setup.controller = type;
    setup.controller_model = nominal_model(problem);
    setup.integrator = Integrator::kRk4;
    const SimulationResult<double, 4> rk4 = run_simulation(setup, false);
    setup.integrator = Integrator::kDopri5;
    const SimulationResult<double, 4> dp = run_simulation(setup, false);
    ASSERT_EQ(rk4.status, SimulationStatus::kOk) << rk4.brief_report();
    ASSERT_EQ(dp.status, SimulationStatus::kOk) << dp.brief_report();
    // dopri5 runs at rel_tol 1e-9 (problem.hpp) and RK4 at 1 ms cut at the path's
    // breakpoints agrees with a 0.25 ms RK4 to ~5e-9 (the seed test below). Observed max
    // 8.6e-10; tightened from 1e-5 to 1e-8.
    for (int i = 0; i < 4; ++i) {
      const double a = rk4.metrics.max_abs_joint_error(i), b = dp.metrics.max_abs_joint_error(i);
      EXPECT_LT(relative_difference(a, b), 1e-8)
          << controller_type_name(type) << " joint " << i + 1 << ": rk4 " << a << " dopri5 " << b;
    }
  }
}

// ------------------------------------------------------------------ 4. Lyapunov

Eigen::MatrixXd closed_loop_matrix(const Vec4& kp, const Vec4& kd) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(8, 8);
  H.topRightCorner(4, 4).setIdentity();
  H.bottomLeftCorner(4, 4) = -Eigen::MatrixXd(kp.asDiagonal());
  H.bottomRightCorner(4, 4) = -Eigen::MatrixXd(kd.asDiagonal());
  return H;
}

TEST(Lyapunov, SolutionSatisfiesTheSpecConventionAndMatchesTheJointBlocks) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> lkp(0.0, 3.0), lkd(0.0, 2.0), lp(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    Vec4 kp, kd;
    for (int i = 0; i < 4; ++i) {
      kp(i) = std::pow(10.0, lkp(rng));
      kd(i) = std::pow(10.0, lkd(rng));
    }
    const double p = std::pow(10.0, lp(rng));
    const Eigen::MatrixXd H = closed_loop_matrix(kp, kd);
    const Eigen::MatrixXd P = p * Eigen::MatrixXd::Identity(8, 8);
    const Eigen::MatrixXd Q = solve_lyapunov(H, P);
    // The residual of the equation. The 64×64 Kronecker system has entries from 1 to 10³
    // (kp ≤ 10³, kd ≤ 10²), so its condition number, and the round-off it amplifies, can be
    // large; 1e-9 ‖P‖ allows cond ≈ 10⁶ (an estimate); observed max 3.0e-14 ‖P‖.
    const double res = (H.transpose() * Q + Q * H + P).norm();
    EXPECT_LT(res, 1e-9 * P.norm()) << "trial " << trial;
    // lyapunov_residual against a value known without its formula: at Q + δI the residual
    // is ‖R + δ(H + Hᵀ)‖ with ‖R‖ = res above, and ‖H + Hᵀ‖_F² = 2 Σ (1 − kp)² + 4 Σ kd².
    {
      const double delta = 1e-3;
      double hh = 0;
      for (int i = 0; i < 4; ++i) hh += 2 * (1 - kp(i)) * (1 - kp(i)) + 4 * kd(i) * kd(i);
      const Eigen::MatrixXd Qd = Q + delta * Eigen::MatrixXd::Identity(8, 8);
      const double expected = delta * std::sqrt(hh);
      // |‖R + δ(H + Hᵀ)‖ − δ‖H + Hᵀ‖| ≤ ‖R‖ (triangle inequality), plus round-off.
      EXPECT_NEAR(lyapunov_residual(H, Qd, P), expected, res + 1e-9 * expected)
          << "trial " << trial;
    }
    // solve_lyapunov symmetrises its result, so this holds by construction (observed 0);
    // it guards that step.
    EXPECT_LT((Q - Q.transpose()).norm(), 1e-12 * Q.norm());
    // H is Hurwitz and P ≻ 0, so Q ≻ 0 (Lyapunov); observed λmin ≥ 6.6e-4.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Q);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    // Per-joint closed forms vs the Kronecker solve: 1e-9 relative for the same conditioning
    // reason (observed max 4e-16 relative); the decoupled blocks are observed exactly 0.
    for (int i = 0; i < 4; ++i) {
      const JointLyapunov<double> s = joint_lyapunov(kp(i), kd(i), p);
      EXPECT_NEAR(Q(i, 4 + i), s.q12, 1e-9 * std::abs(s.q12));
      EXPECT_NEAR(Q(4 + i, i), s.q12, 1e-9 * std::abs(s.q12));
      EXPECT_NEAR(Q(4 + i, 4 + i), s.q22, 1e-9 * s.q22);
      EXPECT_NEAR(Q(i, i), s.q11, 1e-9 * s.q11);
      // Diagonal gains decouple the joints.
      for (int j = 0; j < 4; ++j)
        if (j != i) {
          EXPECT_NEAR(Q(i, j), 0.0, 1e-12 * Q.norm());
          EXPECT_NEAR(Q(i, 4 + j), 0.0, 1e-12 * Q.norm());
          EXPECT_NEAR(Q(4 + i, 4 + j), 0.0, 1e-12 * Q.norm());
        }
    }
  }
}

TEST(Lyapunov, TheTransposedConventionIsNotTheSolution) {
  const Problem problem = seed_problem();
  const Vec4 kp = problem.controller.kp, kd = problem.controller.kd;
  const Eigen::MatrixXd H = closed_loop_matrix(kp, kd);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(8, 8);
  // Q' solves H Q' + Q' Hᵀ = −P (the common slip).
  const Eigen::MatrixXd Qw = solve_lyapunov(H.transpose(), P);
  // Solves its own equation to round-off (observed 1.3e-15); it misses the spec's by 743
  // (observed), far above 1e-3. Its blocks differ from the controller's by 0.505 (q12) and
  // 2.50 (q22), against 1e-3 and 1e-4.
  EXPECT_LT((H * Qw + Qw * H.transpose() + P).norm(), 1e-9);
  EXPECT_GT((H.transpose() * Qw + Qw * H + P).norm(), 1e-3);
  EXPECT_GT(lyapunov_residual(H, Qw, P), 1e-3);
  ControllerGains<double, 4> gains;
  gains.kp = kp;
  gains.kd = kd;
  gains.p_scale = 1.0;
  const RobustController<Model, double> robust(nominal_model(problem), gains);
  for (int i = 0; i < 4; ++i) {
    // Dᵀ Q' = rows 4..7 of Q'; its blocks differ from the controller's.
    EXPECT_GT(std::abs(Qw(4 + i, i) - robust.q12()(i)), 1e-3) << Qw(4 + i, i);
    EXPECT_GT(std::abs(Qw(4 + i, 4 + i) - robust.q22()(i)), 1e-4) << Qw(4 + i, 4 + i);
  }
}

TEST(Lyapunov, TwoByTwoClosedFormByHand) {
  // Hᵀ Q + Q H = −I with H = [0 1; −100 −20]: entry (1,1) gives −200 q12 = −1, entry (2,2)
  // 2 q12 − 40 q22 = −1, entry (1,2) −100 q22 + q11 − 20 q12 = 0.
  const double q12 = 1.0 / 200.0, q22 = (1.0 + 2.0 / 200.0) / 40.0, q11 = 100 * q22 + 20 * q12;
  const JointLyapunov<double> s = joint_lyapunov(100.0, 20.0, 1.0);
  // q12 = 5e-3, q22 ≈ 2.5e-2, q11 ≈ 2.6: about one ULP of each (all observed exactly equal).
  EXPECT_NEAR(s.q12, q12, 1e-16);
  EXPECT_NEAR(s.q22, q22, 1e-16);
  EXPECT_NEAR(s.q11, q11, 1e-14);
  Eigen::Matrix2d H, Q;
  H << 0, 1, -100, -20;
  Q << s.q11, s.q12, s.q12, s.q22;
  // Products of entries up to 100 · 2.6: round-off ~1e-13 at worst (observed exactly 0).
  EXPECT_LT((H.transpose() * Q + Q * H + Eigen::Matrix2d::Identity()).norm(), 1e-13);
  ControllerGains<double, 4> gains;
  const RobustController<Model, double> robust(nominal_model(seed_problem()), gains);
  // The controller's default gains are the same 100 / 20: one ULP (observed exactly equal).
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(robust.q12()(i), q12, 1e-16);
    EXPECT_NEAR(robust.q22()(i), q22, 1e-16);
  }
}

// ------------------------------------------------------------------ 5. robust term

TEST(RobustController, RobustTermFollowsItsDefinition) {
  const Problem problem = seed_problem();
  ControllerGains<double, 4> gains;
  gains.rho = 70.0;
  gains.eps = 0.06;
  const Model nominal = nominal_model(problem);
  const RobustController<Model, double> robust(nominal, gains);
  const InverseDynamicsController<Model, double> id(nominal, gains);
  const double rho = 70.0, eps = 0.06;
  std::mt19937 rng(77);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> lscale(-2.0, 1.5);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Vec4 e, ed;
    for (int i = 0; i < 4; ++i) {
      e(i) = n01(rng);
      ed(i) = n01(rng);
    }
    const double scale = std::pow(10.0, lscale(rng));
    e *= scale;
    ed *= scale;
    const Vec4 z = robust.q12().cwiseProduct(e) + robust.q22().cwiseProduct(ed);
    const Vec4 w = robust.robust_term(e, ed);
    // Both branches are the same few flops in another order: round-off of |w| = 70, observed
    // max 1.5e-14 against 1e-10.
    if (z.norm() >= eps) {
      ++outside;
      EXPECT_NEAR(w.norm(), rho, 1e-10);
      EXPECT_LT((w - rho * z / z.norm()).norm(), 1e-10);
    } else {
      ++inside;
      EXPECT_LT((w - rho * z / eps).norm(), 1e-10);
    }
    // The robust torque is the inverse-dynamics torque plus B̂(q) w.
    JointSetpoint<4> sp;
    sp.q = Vec4(0.2, -0.7, 0.6, 0.1);
    sp.qd = Vec4(0.3, -0.2, 0.1, 0.4);
    sp.qdd = Vec4(1.0, -2.0, 0.5, 3.0);
    const Vec4 q = sp.q - e, qd = sp.qd - ed;
    const Vec4 diff = robust.torque(sp, q, qd) - id.torque(sp, q, qd);
    // Difference of two torques of ~10³ N m: round-off ~1e-12 relative to 1 + |diff|
    // (observed 3.8e-11 absolute, 2.6e-5 of the bound).
    EXPECT_LT((diff - nominal.inertia_matrix(q) * w).norm(), 1e-9 * (1.0 + diff.norm()));
  }
  // log-uniform scale over 3.5 decades puts ~40 % on each side (observed 164 and 236).
  EXPECT_GT(outside, 40);
  EXPECT_GT(inside, 40);

  // Continuity across ‖z‖ = ε.
  for (int trial = 0; trial < 20; ++trial) {
    Vec4 e, ed;
    for (int i = 0; i < 4; ++i) {
      e(i) = n01(rng);
      ed(i) = n01(rng);
    }
    const double z1 = (robust.q12().cwiseProduct(e) + robust.q22().cwiseProduct(ed)).norm();
    const double below = eps * (1 - 1e-9) / z1, above = eps * (1 + 1e-9) / z1;
    const Vec4 w_below = robust.robust_term(Vec4(below * e), Vec4(below * ed));
    const Vec4 w_above = robust.robust_term(Vec4(above * e), Vec4(above * ed));
    // Across ‖z‖ = ε(1 ± 1e-9): w is continuous, so |Δw| ≈ ρ·2e-9 = 1.4e-7 (observed 7e-8);
    // a jump at the switch would be O(ρ).
    EXPECT_LT((w_above - w_below).norm(), 1e-6);
    EXPECT_NEAR(w_above.norm(), rho, 1e-6);
    EXPECT_NEAR(w_below.norm(), rho, 1e-6);
  }
}

// ------------------------------------------------------------------ 6. saturation

TEST(Simulation, SaturationKeepsTheTorqueWithinTheLimits) {
  Problem problem = seed_problem();
  problem.robot.limits.effort = {30, 20, 200, 3};
  const SimulationSetup setup = make_simulation_setup(problem);  // robust on nominal
  ASSERT_EQ(setup.controller, ControllerType::kRobust);
  const SimulationResult<double, 4> r = run_simulation(setup, true);
  EXPECT_NE(r.status, SimulationStatus::kDiverged) << r.brief_report();
  const auto& effort = problem.robot.limits.effort;
  // The clamp returns the limit itself, so |τ| ≤ τmax holds exactly (observed peaks equal
  // to the limits); 1e-12 is round-off margin only.
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(r.metrics.peak_torque(i), effort[i] + 1e-12) << "joint " << i + 1;
    // Every joint reaches its lowered limit on this trajectory.
    EXPECT_NEAR(r.metrics.peak_torque(i), effort[i], 1e-9) << "joint " << i + 1;
  }
  EXPECT_GT(r.metrics.saturation_time, 0.0);  // observed 3.89 s
  // saturation_time against the logged torques. This is bookkeeping: it checks that the
  // recorder's flag and weights agree with the torques it logs, not a physical quantity.
  // To avoid echoing the recorder's own predicate (|τ| ≥ τmax (1 − 1e-12)), a sample counts
  // here only when a torque equals its limit exactly, which is what the clamp returns.
  ASSERT_EQ(r.log.size(), static_cast<std::size_t>(r.steps) + 1);
  double sat = 0.0;
  const double h = setup.setpoints->step;
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    bool at_limit = false;
    for (int i = 0; i < 4; ++i) {
      EXPECT_LE(std::abs(r.log[k].tau(i)), effort[i] + 1e-12);
      at_limit = at_limit || std::abs(r.log[k].tau(i)) == effort[i];
    }
    if (at_limit) sat += (k == 0 || k + 1 == r.log.size()) ? 0.5 * h : h;
  }
  // A sum of ≤ 4001 multiples of 1 ms: round-off ~1e-13 (observed equal).
  EXPECT_NEAR(r.metrics.saturation_time, sat, 1e-12);
  EXPECT_LE(r.metrics.saturation_time, r.end_time + 1e-12);
}

// ------------------------------------------------------------------ 7. noise

TEST(Simulation, MeasurementNoiseIsReproducible) {
  auto run = [](unsigned seed) {
    Problem problem = seed_problem();
    problem.simulation.noise_q = Vec4::Constant(1e-4);
    problem.simulation.noise_qd = Vec4::Constant(1e-3);
    problem.simulation.seed = seed;
    return run_simulation(make_simulation_setup(problem), false);
  };
  const SimulationResult<double, 4> a = run(5), b = run(5), c = run(6);
  const SimulationResult<double, 4> clean = run_simulation(make_simulation_setup(seed_problem()), false);
  ASSERT_EQ(a.status, SimulationStatus::kOk);
  EXPECT_EQ(a.metrics.cost, b.metrics.cost);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.metrics.max_abs_joint_error(i), b.metrics.max_abs_joint_error(i));
    EXPECT_EQ(a.metrics.peak_torque(i), b.metrics.peak_torque(i));
    EXPECT_EQ(a.metrics.chattering(i), b.metrics.chattering(i));
  }
  EXPECT_NE(a.metrics.cost, c.metrics.cost);
  EXPECT_NE(a.metrics.cost, clean.metrics.cost);
  // Noise on q̇ through the robust term's high gain makes the torque chatter (observed 5474
  // against 795 N m clean).
  EXPECT_GT(a.metrics.chattering.sum(), clean.metrics.chattering.sum());
}

// ------------------------------------------------------------------ 8. Jet derivatives

TEST(Simulation, JetDerivativesOfTheCostMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 2>;
  using JetController = RobustController<Model, Jet>;
  Problem problem = seed_problem();
  problem.controller.setpoints = SetpointSource::kIk;
  const SimulationSetup setup = make_simulation_setup(problem);
  const Model plant = plant_model(problem), nominal = nominal_model(problem);
  const SetpointTable<4>& table = *setup.setpoints;

  ControllerGains<Jet, 4> gj;
  for (int i = 0; i < 4; ++i) {
    gj.kp(i) = Jet(setup.gains.kp(i));
    gj.kd(i) = Jet(setup.gains.kd(i));
  }
  gj.kp(2) = Jet(100.0, 1);
  gj.rho = Jet(70.0, 0);
  gj.eps = Jet(0.06);
  gj.p_scale = Jet(1.0);
  const JetController cj(nominal, gj);
  const Vector<Jet, 4> q0 = setup.q0.cast<Jet>();
  const Vector<Jet, 4> qd0 = Vector<Jet, 4>::Constant(Jet(0.0));
  const SimulationResult<Jet, 4> rj =
      simulate_rk4<Model, JetController, Jet>(plant, cj, table, setup.settings, q0, qd0);
  ASSERT_EQ(rj.status, SimulationStatus::kOk);

  auto cost = [&](double rho, double kp3) {
    ControllerGains<double, 4> g = setup.gains;
    g.rho = rho;
    g.kp(2) = kp3;
    const RobustController<Model, double> c(nominal, g);
    return simulate_rk4<Model, RobustController<Model, double>, double>(
               plant, c, table, setup.settings, setup.q0, Vec4::Zero())
        .metrics.cost;
  };
  const double c0 = cost(70.0, 100.0);
  // The Jet's value part is the double computation (observed exactly equal).
  EXPECT_NEAR(rj.metrics.cost.a, c0, 1e-12 * c0);
  const double d_rho = 1e-4 * 70.0, d_kp = 1e-4 * 100.0;
  const double fd_rho = (cost(70.0 + d_rho, 100.0) - cost(70.0 - d_rho, 100.0)) / (2 * d_rho);
  const double fd_kp = (cost(70.0, 100.0 + d_kp) - cost(70.0, 100.0 - d_kp)) / (2 * d_kp);
  EXPECT_NE(fd_rho, 0.0);
  EXPECT_NE(fd_kp, 0.0);
  // Central differences with a relative step δ = 1e-4: truncation (δ x)² f'''/6 ~ 1e-8 of f',
  // round-off ε c0/δ ~ 1e-11 of f'. Observed relative differences 3e-10 (ρ) and 1.0e-8 (K_P3).
  // Tightened from 1e-4 to 1e-6 relative.
  EXPECT_NEAR(rj.metrics.cost.v(0), fd_rho, 1e-6 * std::abs(fd_rho))
      << "d cost / d rho: jet " << rj.metrics.cost.v(0) << " fd " << fd_rho;
  EXPECT_NEAR(rj.metrics.cost.v(1), fd_kp, 1e-6 * std::abs(fd_kp))
      << "d cost / d kp3: jet " << rj.metrics.cost.v(1) << " fd " << fd_kp;
}

// ------------------------------------------------------------------ 9, 10. failures

TEST(Simulation, ADivergingRunEndsWithAStatus) {
  Problem problem = seed_problem();
  problem.controller.type = ControllerType::kPdGravity;
  problem.controller.kp = Vec4::Constant(1e6);
  problem.controller.kd = Vec4::Constant(1e3);
  problem.controller.sample_period = 0.01;
  problem.simulation.saturate = false;
  problem.simulation.on_joint_limit = JointLimitAction::kRecord;
  SimulationResult<double, 4> r;
  EXPECT_NO_THROW({
    const SimulationSetup setup = make_simulation_setup(problem);
    EXPECT_EQ(setup.settings.sample_stride, 10);
    r = run_simulation(setup, true);
  });
  EXPECT_EQ(r.status, SimulationStatus::kDiverged) << r.brief_report();
  EXPECT_FALSE(r.message.empty());
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.end_time, 4.0);  // observed 0.073 s
  EXPECT_TRUE(std::isfinite(r.metrics.cost));
}

TEST(Simulation, StopsWhereTheNominalModelSagsPastTheQuillLimit) {
  Problem problem = seed_problem();
  problem.controller.type = ControllerType::kInverseDynamics;
  problem.controller.model = "nominal";
  problem.simulation.on_joint_limit = JointLimitAction::kStop;
  const SimulationSetup setup = make_simulation_setup(problem);
  const SimulationResult<double, 4> r = run_simulation(setup, true);
  EXPECT_EQ(r.status, SimulationStatus::kJointLimit) << r.brief_report();
  EXPECT_EQ(r.limit_joint, 2);
  EXPECT_NE(r.message.find("joint 3"), std::string::npos) << r.message;
  EXPECT_LT(r.end_time, 4.0);
  EXPECT_GT(r.end_time, 3.0);  // near the end, where the path comes down to d3 = 1 m (3.334 s)
  // The log's last row is the first to leave [0.25, 1] on d3, and nothing left before.
  ASSERT_FALSE(r.log.empty());
  // Observed d3 = 1.00046 m at the stop; 1e-9 is the limits' own tolerance below.
  EXPECT_GT(r.log.back().q(2), 1.0 + 1e-9);
  EXPECT_NEAR(r.log.back().t, r.limit_time, 1e-12);  // the same k·h (observed equal)
  for (std::size_t k = 0; k + 1 < r.log.size(); ++k)
    for (int i = 0; i < 4; ++i)
      ASSERT_TRUE(problem.robot.limits.contains(i, r.log[k].q(i), 1e-9)) << "row " << k;
}

// ------------------------------------------------------------------ 11. independent seed

// Everything below is written from the spec alone (no ScaraModel, no library IK, CLIK,
// controllers, Lyapunov solver or integrator).
namespace spec {

constexpr double d0 = 1.0, a1 = 0.5, a2 = 0.5, l1 = 0.25, l2 = 0.25;
constexpr double ml1 = 25, ml2 = 25, ml3 = 10, ml4 = 0, Il1 = 5, Il2 = 5, Il4 = 1;
constexpr double kr[4] = {1, 1, 50, 20}, Im[4] = {1e-4, 1e-4, 0.01, 0.005},
                 Fm[4] = {1e-4, 1e-4, 0.01, 0.005};
constexpr double g0 = 9.81;

// §4 with a payload added to ml4.
struct Dynamics {
  double m34;
  explicit Dynamics(double payload) : m34(ml3 + ml4 + payload) {}

  Mat4 B(const Vec4& q) const {
    const double c2 = std::cos(q(1));
    const double b11 = Il1 + Il2 + Il4 + Im[0] * kr[0] * kr[0] + Im[1] + Im[2] + Im[3] +
                       ml1 * l1 * l1 + ml2 * (a1 * a1 + l2 * l2 + 2 * a1 * l2 * c2) +
                       m34 * (a1 * a1 + a2 * a2 + 2 * a1 * a2 * c2);
    const double b12 = Il2 + Il4 + Im[1] * kr[1] + Im[2] + Im[3] +
                       ml2 * (l2 * l2 + a1 * l2 * c2) + m34 * (a2 * a2 + a1 * a2 * c2);
    const double b22 =
        Il2 + Il4 + Im[1] * kr[1] * kr[1] + Im[2] + Im[3] + ml2 * l2 * l2 + m34 * a2 * a2;
    const double b13 = -kr[2] * Im[2], b33 = m34 + kr[2] * kr[2] * Im[2];
    const double b14 = Il4 + kr[3] * Im[3], b44 = Il4 + kr[3] * kr[3] * Im[3];
    Mat4 B;
    B << b11, b12, b13, b14,  //
        b12, b22, b13, b14,   //
        b13, b13, b33, 0,     //
        b14, b14, 0, b44;
    return B;
  }

  // n = C q̇ + F q̇ + g with the Christoffel C of §4.
  Vec4 n(const Vec4& q, const Vec4& qd) const {
    const double h = a1 * (ml2 * l2 + m34 * a2) * std::sin(q(1));
    Mat4 C = Mat4::Zero();
    C(0, 0) = -h * qd(1);
    C(0, 1) = -h * (qd(0) + qd(1));
    C(1, 0) = h * qd(0);
    Vec4 F;
    for (int i = 0; i < 4; ++i) F(i) = kr[i] * kr[i] * Fm[i];
    const Vec4 g(0, 0, -m34 * g0, 0);
    return C * qd + F.cwiseProduct(qd) + g;
  }
};

struct Setpoint {
  Vec4 q, qd, qdd;
};

// §3 IK (elbow θ2 < 0), J_A and its time derivative; §6 exact setpoints; §5 path, φ = 0.
Setpoint setpoint(const testing::SpecPath& path, double t) {
  testing::Vec3d x, v, a;
  path.eval(t, x, v, a);
  const double c2 = (x(0) * x(0) + x(1) * x(1) - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  const double th2 = -std::acos(c2), s2 = std::sin(th2);
  const double th1 = std::atan2(x(1), x(0)) - std::atan2(a2 * s2, a1 + a2 * c2);
  Setpoint s;
  s.q = Vec4(th1, th2, d0 - x(2), 0.0 - th1 - th2);
  const double s1 = std::sin(th1), c1 = std::cos(th1);
  const double s12 = std::sin(th1 + th2), c12 = std::cos(th1 + th2);
  Mat4 J;
  J << -a1 * s1 - a2 * s12, -a2 * s12, 0, 0,  //
      a1 * c1 + a2 * c12, a2 * c12, 0, 0,     //
      0, 0, -1, 0,                            //
      1, 1, 0, 1;
  const Eigen::PartialPivLU<Mat4> lu(J);
  s.qd = lu.solve(Vec4(v(0), v(1), v(2), 0.0));
  const double w1 = s.qd(0), w12 = s.qd(0) + s.qd(1);
  Mat4 Jd = Mat4::Zero();
  Jd(0, 0) = -a1 * c1 * w1 - a2 * c12 * w12;
  Jd(0, 1) = -a2 * c12 * w12;
  Jd(1, 0) = -a1 * s1 * w1 - a2 * s12 * w12;
  Jd(1, 1) = -a2 * s12 * w12;
  s.qdd = lu.solve(Vec4(Vec4(a(0), a(1), a(2), 0.0) - Jd * s.qd));
  return s;
}

// The path's breakpoints: every segment's start, end of blend, start of blend and end
// (§5), where q̈_d jumps.
std::vector<double> breakpoints(const testing::SpecPath& path) {
  std::vector<double> out;
  double advance = 0;
  for (int j = 1; j < 5; ++j) {
    if (j >= 2) advance += path.dt;
    const double L = (path.p[j] - path.p[j - 1]).norm(), T = path.t[j] - path.t[j - 1];
    const double a = path.k * 4 * L / (T * T);
    const double tc = T / 2 - 0.5 * std::sqrt((T * T * a - 4 * L) / a);
    const double start = path.t[j - 1] - advance;
    for (double b : {start, start + tc, start + T - tc, start + T}) out.push_back(b);
  }
  return out;
}

struct Summary {
  Vec4 max_error = Vec4::Zero(), peak_torque = Vec4::Zero();
};

// The closed loop of §7/§8: plant with the payload, controller on the 0 kg model,
// τ clamped to τmax, classical RK4 with the controller evaluated at every stage, from rest
// at q_d(0). With `split`, a step that contains a breakpoint of the path is cut there (two
// RK4 substeps), so that RK4 never integrates across a jump of q̈_d.
Summary simulate(bool robust, double h, double duration, int sample_every, bool split) {
  const testing::SpecPath path;
  const std::vector<double> jumps = breakpoints(path);
  const Dynamics plant(5.0), model(0.0);
  const double kp = 100, kd = 20, rho = 70, eps = 0.06, p = 1;
  // Hᵀ Q + Q H = −P per joint, H = [0 1; −kp −kd], P = p I: entries (1,1) and (2,2).
  const double q12 = p / (2 * kp), q22 = (p + 2 * q12) / (2 * kd);
  const Vec4 tau_max(100, 60, 700, 10);
  auto control = [&](const Setpoint& sp, const Vec4& q, const Vec4& qd) {
    const Vec4 e = sp.q - q, ed = sp.qd - qd;
    Vec4 y = sp.qdd + kd * ed + kp * e;
    if (robust) {
      const Vec4 z = q12 * e + q22 * ed;
      y += z.norm() >= eps ? Vec4(rho * z / z.norm()) : Vec4(rho * z / eps);
    }
    Vec4 tau = model.B(q) * y + model.n(q, qd);
    for (int i = 0; i < 4; ++i) tau(i) = std::max(-tau_max(i), std::min(tau_max(i), tau(i)));
    return tau;
  };
  auto accel = [&](const Setpoint& sp, const Vec4& q, const Vec4& qd) {
    return Vec4(plant.B(q).ldlt().solve(control(sp, q, qd) - plant.n(q, qd)));
  };
  // One classical RK4 step over [t0, t0 + hs]; the first and last stages are evaluated a
  // hair inside the interval, on the side of the jump that the step integrates.
  auto rk4 = [&](double t0, double hs, Vec4& q, Vec4& qd) {
    const double inset = split ? 1e-9 * hs : 0.0;
    const Setpoint s0 = setpoint(path, t0 + inset), sm = setpoint(path, t0 + 0.5 * hs),
                   s1 = setpoint(path, t0 + hs - inset);
    const Vec4 k1q = qd, k1v = accel(s0, q, qd);
    const Vec4 k2q = qd + 0.5 * hs * k1v, k2v = accel(sm, q + 0.5 * hs * k1q, k2q);
    const Vec4 k3q = qd + 0.5 * hs * k2v, k3v = accel(sm, q + 0.5 * hs * k2q, k3q);
    const Vec4 k4q = qd + hs * k3v, k4v = accel(s1, q + hs * k3q, k4q);
    q += hs / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += hs / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  };
  Summary out;
  Vec4 q = setpoint(path, 0.0).q, qd = Vec4::Zero();
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    if (k % sample_every == 0) {
      const Setpoint sp = setpoint(path, t);
      out.max_error = out.max_error.cwiseMax((sp.q - q).cwiseAbs());
      out.peak_torque = out.peak_torque.cwiseMax(control(sp, q, qd).cwiseAbs());
    }
    if (k == steps) break;
    double t0 = t;
    if (split)
      for (double b : jumps)
        if (b > t0 + 1e-9 * h && b < t + h - 1e-9 * h) {
          rk4(t0, b - t0, q, qd);
          t0 = b;
        }
    rk4(t0, t + h - t0, q, qd);
  }
  return out;
}

}  // namespace spec

TEST(SeedScenario, MatchesAnIndependentImplementationOfTheSpec) {
  Problem problem = seed_problem();
  problem.controller.setpoints = SetpointSource::kIk;
  const std::vector<SeedCase> cases = run_seed_scenario(problem, false);
  ASSERT_EQ(cases.size(), 3u);
  for (const auto& [name, robust] :
       {std::pair<std::string, bool>{"inverse_dynamics_nominal", false},
        std::pair<std::string, bool>{"robust_nominal", true}}) {
    const SimulationResult<double, 4>& lib = find_case(cases, name).result;
    ASSERT_NE(lib.status, SimulationStatus::kDiverged) << name << ": " << lib.brief_report();
    EXPECT_NEAR(lib.end_time, 4.0, 1e-12) << name;  // round-off of k·h (observed equal)
    // Plain RK4 at 0.25 ms (sampled every 1 ms): 1 %. RK4 across a jump of q̈_d is only
    // first order locally; observed max 0.13 % (error) and 6.7e-3 % (torque).
    const spec::Summary ref = spec::simulate(robust, 0.25e-3, 4.0, 4, false);
    // The same with the steps cut at the path's breakpoints: RK4's full order, so the
    // library's 1 ms RK4 should agree far more closely: the difference is the 1 ms run's
    // O(h⁴) error, observed max 1.9e-9 (error) and 4.8e-9 (torque) relative. Tightened from
    // 1e-5 to 1e-7, a factor 20 above what is observed.
    const spec::Summary fine = spec::simulate(robust, 0.25e-3, 4.0, 4, true);
    for (int i = 0; i < 4; ++i) {
      const double a = lib.metrics.max_abs_joint_error(i);
      EXPECT_LT(relative_difference(a, ref.max_error(i)), 0.01)
          << name << " joint " << i + 1 << ": library " << a << ", independent "
          << ref.max_error(i);
      EXPECT_LT(relative_difference(a, fine.max_error(i)), 1e-7)
          << name << " joint " << i + 1 << ": library " << a << ", independent (split) "
          << fine.max_error(i);
      const double ta = lib.metrics.peak_torque(i);
      EXPECT_LT(relative_difference(ta, ref.peak_torque(i)), 0.01)
          << name << " joint " << i + 1 << " peak torque: library " << ta << ", independent "
          << ref.peak_torque(i);
      EXPECT_LT(relative_difference(ta, fine.peak_torque(i)), 1e-7)
          << name << " joint " << i + 1 << " peak torque: library " << ta
          << ", independent (split) " << fine.peak_torque(i);
    }
    if (!robust) {
      // Spec §8: with the nominal model the error is largest on joint 3.
      int largest = 0;
      ref.max_error.maxCoeff(&largest);
      EXPECT_EQ(largest, 2) << ref.max_error.transpose();
    }
  }
  // Spec §8: the robust term reduces the joint-3 error (independent numbers; observed 0.0149
  // against 0.0191 m).
  EXPECT_LT(spec::simulate(true, 0.25e-3, 4.0, 4, false).max_error(2),
            spec::simulate(false, 0.25e-3, 4.0, 4, false).max_error(2));
}

}  // namespace
}  // namespace robotune
