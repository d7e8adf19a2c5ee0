// The SCARA model against independent references: finite differences, identities of
// Lagrangian mechanics, the seed report's b_ij / c_ij expressions, and an energy balance.

#include <random>

#include <Eigen/Eigenvalues>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "robotune/types.hpp"
#include "robotune/model/scara.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune {
namespace {

using Model = ScaraModel<double>;

class ScaraModelTest : public ::testing::Test {
 protected:
  Problem problem = seed_problem();
  Model model = plant_model(problem);
  std::mt19937 rng{12345};

  Vec4 random_q() {
    const auto& lim = problem.robot.limits;
    Vec4 q;
    for (int i = 0; i < 4; ++i)
      q(i) = std::uniform_real_distribution<double>(lim.lower[i], lim.upper[i])(rng);
    return q;
  }
  Vec4 random_vec(double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return Vec4(u(rng), u(rng), u(rng), u(rng));
  }
};

TEST_F(ScaraModelTest, InertiaMatrixIsSymmetricPositiveDefinite) {
  for (int k = 0; k < 200; ++k) {
    const Matrix<double, 4> B = model.inertia_matrix(random_q());
    // Symmetry holds by construction (b_ij is written once for both entries): observed 0
    // exactly; 1e-14 is a few ULPs of |B| ≈ 30. PD: smallest eigenvalue observed 2.34.
    EXPECT_LT((B - B.transpose()).norm(), 1e-14);
    Eigen::SelfAdjointEigenSolver<Matrix<double, 4>> eig(B);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST_F(ScaraModelTest, BdotMinusTwoCIsSkewSymmetric) {
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Vec4 q = random_q(), qd = random_vec(2.0);
    // Ḃ = dB/dt along q̇, by central differences.
    const Matrix<double, 4> Bdot =
        (model.inertia_matrix(Vec4(q + h * qd)) - model.inertia_matrix(Vec4(q - h * qd))) /
        (2 * h);
    const Matrix<double, 4> N = Bdot - 2.0 * model.coriolis_matrix(q, qd);
    // Central differences at h = 1e-6: truncation h²B'''/6 ≈ 1e-12, round-off ε|B|/h ≈
    // 2e-16·30/1e-6 ≈ 7e-9 per entry. Observed max 8.9e-9 (‖N+Nᵀ‖) and 4.5e-9 (below).
    EXPECT_LT((N + N.transpose()).norm(), 1e-7) << N;
    // Christoffel C also satisfies Ḃ = C + Cᵀ.
    const Matrix<double, 4> C = model.coriolis_matrix(q, qd);
    EXPECT_LT((Bdot - C - C.transpose()).norm(), 1e-7);
  }
}

TEST_F(ScaraModelTest, ChristoffelSymbolsFromFiniteDifferencesOfB) {
  // c_ij = Σ_k ½ (∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k, with ∂B/∂q_k by differences.
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec4 q = random_q(), qd = random_vec(2.0);
    std::array<Matrix<double, 4>, 4> dB;
    for (int k = 0; k < 4; ++k) {
      Vec4 e = Vec4::Zero();
      e(k) = h;
      dB[k] = (model.inertia_matrix(Vec4(q + e)) - model.inertia_matrix(Vec4(q - e))) / (2 * h);
    }
    Matrix<double, 4> C = Matrix<double, 4>::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
          C(i, j) += 0.5 * (dB[k](i, j) + dB[j](i, k) - dB[i](j, k)) * qd(k);
    // Round-off of the central differences as above (ε|B|/h ≈ 7e-9): observed max 3.9e-9.
    EXPECT_LT((C - model.coriolis_matrix(q, qd)).norm(), 1e-7);
  }
}

TEST_F(ScaraModelTest, JacobianMatchesFiniteDifferencesOfKinematics) {
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec4 q = random_q();
    Matrix<double, 4> J_fd;
    for (int k = 0; k < 4; ++k) {
      Vec4 e = Vec4::Zero();
      e(k) = h;
      J_fd.col(k) =
          (model.forward_kinematics(Vec4(q + e)) - model.forward_kinematics(Vec4(q - e))) /
          (2 * h);
    }
    // |k(q)| ≈ 1 m: round-off ε|k|/h ≈ 2e-10 per entry, truncation h²/6 ≈ 2e-13.
    // Observed max 5.3e-10.
    EXPECT_LT((J_fd - model.analytic_jacobian(q)).norm(), 1e-8);
  }
}

TEST_F(ScaraModelTest, JacobianDerivativeMatchesFiniteDifferencesOfJacobian) {
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec4 q = random_q(), qd = random_vec(3.0);
    const Matrix<double, 4> Jd_fd = (model.analytic_jacobian(Vec4(q + h * qd)) -
                                     model.analytic_jacobian(Vec4(q - h * qd))) /
                                    (2 * h);
    // |J| ≈ 1: round-off ε|J|/h ≈ 2e-10. Observed max 2.1e-10; 1e-8 (tightened from
    // 1e-7) leaves a factor 47.
    EXPECT_LT((Jd_fd - model.jacobian_derivative(q, qd)).norm(), 1e-8);
  }
}

TEST_F(ScaraModelTest, JacobianDeterminantVanishesAtTheElbowSingularity) {
  // det is a sum of products of O(1) entries: round-off ~1e-16 (observed 2.8e-17), so
  // 1e-12 is pure round-off margin. At θ2 = 0 the two planar columns are parallel: observed
  // exactly 0.
  for (int trial = 0; trial < 20; ++trial) {
    const Vec4 q = random_q();
    EXPECT_NEAR(model.analytic_jacobian(q).determinant(), model.jacobian_determinant(q), 1e-12);
  }
  EXPECT_NEAR(model.analytic_jacobian(Vec4(0.3, 0.0, 0.5, 0.0)).determinant(), 0.0, 1e-15);
}

TEST_F(ScaraModelTest, InverseKinematicsRoundTripAcrossTheWorkspace) {
  // Closed-form IK then FK on |x| ≈ 1: round-off only, observed max 9.2e-16 < 1e-12. The
  // limits and the "same q" match allow 1e-9 for acos/atan2 round-off near the limits.
  // Skipping |sin θ2| < 1e-3 drops about 0.1 % of the draws (observed 1998 of 2000 solved;
  // 1900 allows 5 %).
  int solved = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec4 q = random_q();
    if (std::abs(std::sin(q(1))) < 1e-3) continue;
    const Vec4 x = model.forward_kinematics(q);
    const IkResult ik = inverse_kinematics(model, x);
    ASSERT_TRUE(ik.ok()) << ik.message << " q=" << q.transpose();
    bool found = false;
    for (int s = 0; s < ik.count; ++s) {
      Vec4 dx = model.forward_kinematics(ik.solutions[s]) - x;
      dx(3) = std::remainder(dx(3), 2 * kPi);  // θ4 may be shifted by 2π into its limits
      EXPECT_LT(dx.norm(), 1e-12);
      for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(problem.robot.limits.contains(i, ik.solutions[s](i), 1e-9));
      found = found || (ik.solutions[s] - q).norm() < 1e-9;
    }
    EXPECT_TRUE(found) << "the original q is one of the solutions: " << q.transpose();
    ++solved;
  }
  EXPECT_GT(solved, 1900);
}

TEST_F(ScaraModelTest, InverseKinematicsSeedWaypointsHaveOneElbowDownSolution) {
  // Spec §3: for the seed waypoints exactly one solution, with θ2 < 0.
  for (const Waypoint& w : problem.trajectory.waypoints) {
    const IkResult ik = inverse_kinematics(model, Vec4(w.position(0), w.position(1),
                                                       w.position(2), 0.0));
    ASSERT_EQ(ik.count, 1) << ik.message;
    EXPECT_LT(ik.solutions[0](1), 0.0);
  }
}

TEST_F(ScaraModelTest, InverseKinematicsNamesTheLimitThatExcludesTheTarget) {
  EXPECT_NE(inverse_kinematics(model, Vec4(2, 0, 0.5, 0)).message.find("annulus"),
            std::string::npos);
  EXPECT_NE(inverse_kinematics(model, Vec4(0.5, 0, 0.9, 0)).message.find("d3"),
            std::string::npos);
  // Behind the base: θ1 would leave [−π/2, π/2] for both elbows.
  const IkResult behind = inverse_kinematics(model, Vec4(-0.8, 0.0, 0.5, 0));
  EXPECT_FALSE(behind.ok());
  EXPECT_NE(behind.message.find("theta"), std::string::npos) << behind.message;
}

TEST_F(ScaraModelTest, MatchesTheSeedReportExpressions) {
  // The seed report's b_ij, c_ij with a1 = a2 = 0.5 substituted (its typing errors fixed:
  // b11 lists Im1 kr1², b33 uses m34 = ml3 + ml4, c12 multiplies (θ̇1 + θ̇2)).
  const ScaraParameters& p = problem.robot.scara;
  const double m34 = p.ml3 + p.ml4 + problem.plant_payload;
  // Tolerances are round-off of the two formulas: 1e-12 where a sum of terms of size up to
  // ~30 is compared (observed max 1.4e-14), 1e-15 where both sides are the same one or two
  // products (observed 0 exactly).
  for (int trial = 0; trial < 20; ++trial) {
    const Vec4 q = random_q(), qd = random_vec(2.0);
    const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
    const double l2 = p.l2, Il1 = p.Il1, Il2 = p.Il2, Il4 = p.Il4;
    const double Im1 = p.Im[0], Im2 = p.Im[1], Im3 = p.Im[2], Im4 = p.Im[3];
    const double kr1 = p.kr[0], kr2 = p.kr[1], kr3 = p.kr[2], kr4 = p.kr[3];
    const Matrix<double, 4> B = model.inertia_matrix(q);
    EXPECT_NEAR(B(0, 0), p.l1 * p.l1 * p.ml1 + (0.25 + l2 * l2 + l2 * c2) * p.ml2 +
                             (0.5 + 0.5 * c2) * m34 + Il1 + Il2 + Il4 + Im1 * kr1 * kr1 + Im2 +
                             Im3 + Im4, 1e-12);
    EXPECT_NEAR(B(0, 1), (0.5 * l2 * c2 + l2 * l2) * p.ml2 + (0.25 + 0.25 * c2) * m34 + Il2 +
                             Il4 + Im2 * kr2 + Im3 + Im4, 1e-12);
    EXPECT_NEAR(B(1, 1), l2 * l2 * p.ml2 + 0.25 * m34 + Il2 + Il4 + Im2 * kr2 * kr2 + Im3 + Im4,
                1e-12);
    EXPECT_NEAR(B(0, 2), -kr3 * Im3, 1e-15);
    EXPECT_NEAR(B(1, 2), -kr3 * Im3, 1e-15);
    EXPECT_NEAR(B(0, 3), Il4 + kr4 * Im4, 1e-15);
    EXPECT_NEAR(B(1, 3), Il4 + kr4 * Im4, 1e-15);
    EXPECT_NEAR(B(2, 2), m34 + Im3 * kr3 * kr3, 1e-12);
    EXPECT_NEAR(B(3, 3), Il4 + kr4 * kr4 * Im4, 1e-15);
    EXPECT_EQ(B(2, 3), 0.0);
    const Matrix<double, 4> C = model.coriolis_matrix(q, qd);
    const double c = (-l2 * p.ml2 * s2 - 0.5 * m34 * s2) / 2.0;
    EXPECT_NEAR(C(0, 0), c * qd(1), 1e-12);
    EXPECT_NEAR(C(0, 1), c * (qd(0) + qd(1)), 1e-12);
    EXPECT_NEAR(C(1, 0), -c * qd(0), 1e-12);
    EXPECT_NEAR(model.gravity_torque(q)(2), -m34 * 9.81, 1e-12);
  }
}

TEST_F(ScaraModelTest, ForwardDynamicsInvertsInverseDynamics) {
  for (int trial = 0; trial < 100; ++trial) {
    const Vec4 q = random_q(), qd = random_vec(2.0), qdd = random_vec(5.0);
    const Vec4 tau = model.inverse_dynamics(q, qd, qdd);
    // LDLᵀ solve, λmin(B) ≥ 2.3, |q̈| ≤ 10: round-off ~1e-14 (observed max 8.9e-15).
    // Tightened from 1e-10 to 1e-12.
    EXPECT_LT((model.forward_dynamics(q, qd, tau) - qdd).norm(), 1e-12);
    // n = C q̇ + F q̇ + g, computed without forming C.
    const Vec4 n = model.coriolis_matrix(q, qd) * qd + model.friction_matrix() * qd +
                   model.gravity_torque(q);
    EXPECT_LT((model.nonlinear_terms(q, qd) - n).norm(), 1e-12);  // observed 3.6e-15
  }
}

TEST_F(ScaraModelTest, PayloadAddsOnlyToTheQuillMass) {
  const Model empty = nominal_model(problem);
  const Vec4 q = random_q();
  const Matrix<double, 4> dB = model.inertia_matrix(q) - empty.inertia_matrix(q);
  const double m = problem.plant_payload, a1 = 0.5, a2 = 0.5;
  // Differences of two B's of size ~30: round-off ~1e-14 (observed 1.8e-15, 0, 0).
  EXPECT_NEAR(dB(0, 0), m * (a1 * a1 + a2 * a2 + 2 * a1 * a2 * std::cos(q(1))), 1e-12);
  EXPECT_NEAR(dB(2, 2), m, 1e-12);
  EXPECT_NEAR(dB(3, 3), 0.0, 1e-15);
}

// d/dt (T + U) = q̇ᵀ (τ − F q̇): integrate an unforced motion (τ = 0) with RK4 at a small
// step and compare the energy change with the friction work.
TEST_F(ScaraModelTest, PowerBalanceAlongAnUnforcedMotion) {
  using State = Vector<double, 9>;  // q, q̇, friction work
  const Vec4 zero = Vec4::Zero();
  auto f = [&](const State& s) {
    const Vec4 q = s.head<4>(), qd = s.segment<4>(4);
    State ds;
    ds.head<4>() = qd;
    ds.segment<4>(4) = model.forward_dynamics(q, qd, zero);
    ds(8) = qd.dot(model.friction_matrix() * qd);
    return ds;
  };
  State s = State::Zero();
  s.head<4>() = Vec4(0.2, -0.9, 0.4, 0.1);
  s.segment<4>(4) = Vec4(1.5, -2.0, 0.0, 3.0);
  auto energy = [&](const State& st) {
    const Vec4 q = st.head<4>(), qd = st.segment<4>(4);
    return model.kinetic_energy(q, qd) + model.potential_energy(q);
  };
  const double E0 = energy(s), h = 1e-4;
  for (int k = 0; k < 5000; ++k) {
    const State k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2),
                k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_GT(s(8), 1.0);  // friction did measurable work (observed 17.3 J)
  // RK4 at h = 1e-4: global error O(h⁴) ≈ 1e-16 times the state's fourth derivatives, plus
  // round-off of 5000 steps on E0 ≈ 117 J. Observed |Δ| = 2.5e-13 J; 1e-11·|E0| = 1.2e-9 J
  // (tightened from 1e-8·|E0|) still leaves a factor 4700 for other platforms' libm.
  EXPECT_NEAR(energy(s) - E0, -s(8), 1e-11 * std::abs(E0));
}

TEST_F(ScaraModelTest, JetInstantiationGivesDerivativesThatMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 4>;
  const Vec4 q = random_q(), qd = random_vec(2.0), qdd = random_vec(5.0);
  Vector<Jet, 4> qj;
  for (int i = 0; i < 4; ++i) qj(i) = Jet(q(i), i);
  const Vector<Jet, 4> tau = model.inverse_dynamics(qj, qd.cast<Jet>().eval(),
                                                    qdd.cast<Jet>().eval());
  const Vector<Jet, 4> x = model.forward_kinematics(qj);
  const double h = 1e-6;
  for (int k = 0; k < 4; ++k) {
    Vec4 e = Vec4::Zero();
    e(k) = h;
    const Vec4 dtau = (model.inverse_dynamics(Vec4(q + e), qd, qdd) -
                       model.inverse_dynamics(Vec4(q - e), qd, qdd)) / (2 * h);
    const Vec4 dx =
        (model.forward_kinematics(Vec4(q + e)) - model.forward_kinematics(Vec4(q - e))) / (2 * h);
    // Central differences at h = 1e-6: round-off ε|τ|/h with |τ| up to ~500 N m gives
    // ~1e-7; observed max 2.5e-9 (∂τ/∂q, bound 3.6e-5 there) and 1.4e-10 (∂x/∂q, |x| ≈ 1).
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(tau(i).v(k), dtau(i), 1e-6 * (1 + std::abs(dtau(i))));
      EXPECT_NEAR(x(i).v(k), dx(i), 1e-8);
    }
  }
  // Forward dynamics through the structured solve: value and ∂q̈/∂q by differences.
  const Vec4 tau0 = model.inverse_dynamics(q, qd, qdd);
  const Vector<Jet, 4> qddj = model.forward_dynamics(qj, qd.cast<Jet>().eval(), tau0.cast<Jet>().eval());
  // The value part is the double computation: round-off as in FD∘ID (observed 8.9e-16);
  // the derivative part is FD round-off as above (observed 6.1e-10).
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(qddj(i).a, qdd(i), 1e-10);
  for (int k = 0; k < 4; ++k) {
    Vec4 e = Vec4::Zero();
    e(k) = h;
    const Vec4 d = (model.forward_dynamics(Vec4(q + e), qd, tau0) -
                    model.forward_dynamics(Vec4(q - e), qd, tau0)) / (2 * h);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(qddj(i).v(k), d(i), 1e-6 * (1 + std::abs(d(i))));
  }
  // A whole model instantiated on Jet (its parameters are Jets too).
  const ScaraModel<Jet> jm = model.cast<Jet>();
  const Vector<Jet, 4> tau2 = jm.inverse_dynamics(qj, qd.cast<Jet>().eval(),
                                                  qdd.cast<Jet>().eval());
  // Same code with Jet parameters whose derivative parts are zero: observed equal bit for
  // bit; 1e-12 is round-off margin only (a compile-and-plumbing check, not an oracle).
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(tau2(i).v(k), tau(i).v(k), 1e-12);
}

TEST_F(ScaraModelTest, BaseParametersOfTheSeed) {
  // Hand computation from spec §2 with the 5 kg payload (m34 = 15). Tolerances are a few
  // ULPs of each value (1e-15 for O(1), 1e-14 for ~10, 1e-12 for sums up to ~40); every
  // one is observed equal exactly.
  const auto pi = Model::base_parameters(problem.robot.scara, 5.0);
  EXPECT_NEAR(pi(5), 15.0, 1e-15);
  EXPECT_NEAR(pi(1), 0.5 * (25 * 0.25 + 15 * 0.5), 1e-14);
  EXPECT_NEAR(pi(4), 15 + 2500 * 0.01, 1e-12);
  EXPECT_NEAR(pi(8), 1 + 400 * 0.005, 1e-14);
  EXPECT_NEAR(pi(11), 2500 * 0.01, 1e-12);
  // π1 = Il1+Il2+Il4 + Im1 kr1² + Im2+Im3+Im4 + ml1 l1² + ml2 (a1²+l2²) + m34 (a1²+a2²)
  EXPECT_NEAR(pi(0), 5 + 5 + 1 + 1e-4 + 1e-4 + 0.01 + 0.005 + 25 * 0.0625 + 25 * 0.3125 + 15 * 0.5, 1e-12);
  // π3 = Il2+Il4 + Im2 kr2 + Im3+Im4 + ml2 l2² + m34 a2², π4 the same with Im2 kr2²
  EXPECT_NEAR(pi(2), 5 + 1 + 1e-4 + 0.01 + 0.005 + 25 * 0.0625 + 15 * 0.25, 1e-12);
  EXPECT_NEAR(pi(3), pi(2), 1e-15);  // kr2 = 1
  EXPECT_NEAR(pi(6), 50 * 0.01, 1e-15);     // kr3 Im3
  EXPECT_NEAR(pi(7), 1 + 20 * 0.005, 1e-15);  // Il4 + kr4 Im4
}

}  // namespace
}  // namespace robotune
