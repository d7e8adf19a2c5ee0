// The CLIK for any serial chain (clik/chain_clik.hpp) on the UR5 and the Panda (DH files):
// accuracy on a 6-D via-point path with anticipation, RK4's fourth order, the closed-form
// error dynamics off the path (ë + K_D ė + K_P e = 0 and ė = −K e for the position rows), the
// null-space motion's effect on the joint-limit margin, the quaternion error against the
// reported angle, the yaw row against finite differences, the setpoint table against the
// CLIK law evaluated independently, and no allocation per step.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robotune/clik/chain_clik.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/dh_loader.hpp"

// Replaces operator new of the whole test executable (it only counts): the allocation test.
#include "support/allocation_counter.hpp"

namespace robotune {
namespace {

const std::string kRobots = ROBOTUNE_SOURCE_DIR "/robots/";

using Ur5 = SerialChain<double, 6>;
using Panda = SerialChain<double, 7>;

const Ur5& ur5() {
  static const Ur5 chain(load_dh_file(kRobots + "ur5.yaml"));
  return chain;
}
const Panda& panda() {
  static const Panda chain(load_dh_file(kRobots + "panda.yaml"));
  return chain;
}

// A 3-waypoint pose path through the tool poses of q_a + w·dq (w = 0, 1, 2): the
// orientation turns in both segments, and the second segment starts 0.3 s early
// (anticipation), so two segments overlap in [0.7, 1] s.
template <int N>
PosePath path_through(const SerialChain<double, N>& chain, const Vector<double, N>& q_a,
                      const Vector<double, N>& dq) {
  std::vector<Vector<double, 3>> p;
  std::vector<Eigen::Matrix3d> R;
  for (int w = 0; w < 3; ++w) {
    const FramePose<double> pose = chain.tool_pose(Vector<double, N>(q_a + w * dq));
    p.push_back(pose.position);
    R.push_back(pose.rotation);
  }
  ViaPointPath<3> position(p, {0.0, 1.0, 2.0}, {0.3}, 1.5);
  OrientationPath orientation(R, position);
  return PosePath(std::move(position), std::move(orientation));
}

// q0 on the path: the numerical IK of the first pose, started 0.05 rad away from q_a.
template <int N>
Vector<double, N> start_on(const SerialChain<double, N>& chain, const PosePath& path, const Vector<double, N>& q_a,
                           TaskKind task = TaskKind::kPose) {
  const PoseSample x = path.evaluate(0.0);
  IkTarget target;
  target.position = x.p;
  target.rotation = x.R;
  target.yaw = std::atan2(x.R(1, 0), x.R(0, 0));
  IkSettings ik;
  ik.task = task;
  const IkSolution<N> s = solve_inverse_kinematics(chain, target, Vector<double, N>(q_a.array() + 0.05), ik, &q_a);
  EXPECT_TRUE(s.converged) << s.message;
  return s.q;
}

const Vector<double, 6> kUr5A = (Vector<double, 6>() << 0.3, -1.2, 1.4, -1.0, 1.2, 0.4).finished();
const Vector<double, 6> kUr5Dq = (Vector<double, 6>() << 0.4, 0.3, -0.5, 0.4, -0.3, 0.6).finished();
// The Panda's path drives joint 3 from 2.0 rad towards its upper limit (2.8973 rad; 2.7 at the
// last waypoint), a joint the self-motion (the elbow turning about the shoulder-wrist line)
// moves, so the null-space motion has something to do; the others stay far from theirs.
const Vector<double, 7> kPandaA = (Vector<double, 7>() << 0.1, -0.3, 2.0, -2.0, 0.1, 1.8, 0.5).finished();
const Vector<double, 7> kPandaDq = (Vector<double, 7>() << 0.2, 0.2, 0.35, 0.2, 0.3, -0.2, 0.3).finished();

constexpr double kDuration = 2.5;  // [s]: the path arrives at 1.7 s (anticipation 0.3 s)

TEST(ChainClik, TaskKindsParseAndNameTheirRows) {
  for (TaskKind k : {TaskKind::kPosition, TaskKind::kPositionYaw, TaskKind::kPose})
    EXPECT_EQ(parse_task_kind(task_kind_name(k)), k);
  EXPECT_EQ(task_rows(TaskKind::kPosition), 3);
  EXPECT_EQ(task_rows(TaskKind::kPositionYaw), 4);
  EXPECT_EQ(task_rows(TaskKind::kPose), 6);
  try {
    parse_task_kind("orientation");
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'orientation'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("position_yaw"), std::string::npos) << e.what();
  }
}

TEST(ChainClik, Ur5PoseTaskSecondOrderIsExactOnThePathAndFourthOrder) {
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  const Vector<double, 6> q0 = start_on(ur5(), path, kUr5A);
  ChainClikSettings s;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, q0, kDuration, 0.01);
  ASSERT_TRUE(r.finite) << r.brief_report();
  EXPECT_EQ(r.redundancy, 0);
  EXPECT_EQ(r.samples.size(), 251u);
  // The bound (issue 13, "Must show").
  EXPECT_LT(r.max_position_error, 1e-6) << r.brief_report();
  EXPECT_LT(r.max_orientation_error, 1e-6) << r.brief_report();
  // The run moves: the last sample is the last waypoint's pose, reached through IK's q0.
  const FramePose<double> end = ur5().tool_pose(r.samples.back().q);
  EXPECT_LT((end.position - path.evaluate(kDuration).p).norm(), 1e-6);
  EXPECT_GT((r.samples.back().q - q0).norm(), 0.5);

  // RK4 on a path split at its breakpoints is fourth order: with the step halved from 8 ms to
  // 4 ms the error falls by 2⁴ = 16 (≥ 8 asked, leaving room for the higher-order terms).
  // Coarse steps keep the errors far above round-off.
  s.step = 8e-3;
  const ChainClikResult<6> coarse = run_chain_clik(ur5(), path, s, q0, 2.4, 0.08);
  s.step = 4e-3;
  const ChainClikResult<6> fine = run_chain_clik(ur5(), path, s, q0, 2.4, 0.08);
  ASSERT_GT(fine.max_position_error, 1e-12);
  EXPECT_GT(coarse.max_position_error / fine.max_position_error, 8.0)
      << coarse.max_position_error << " vs " << fine.max_position_error;
  EXPECT_GT(coarse.max_orientation_error / fine.max_orientation_error, 8.0)
      << coarse.max_orientation_error << " vs " << fine.max_orientation_error;
}

TEST(ChainClik, PandaNullSpaceMotionRaisesTheJointLimitMarginAndKeepsTheTask) {
  const PosePath path = path_through(panda(), kPandaA, kPandaDq);
  const Vector<double, 7> q0 = start_on(panda(), path, kPandaA);
  ChainClikSettings s;
  const ChainClikResult<7> with = run_chain_clik(panda(), path, s, q0, kDuration, 0.01);
  s.null_space = false;
  const ChainClikResult<7> without = run_chain_clik(panda(), path, s, q0, kDuration, 0.01);
  ASSERT_TRUE(with.finite && without.finite);
  EXPECT_EQ(with.redundancy, 1);
  EXPECT_TRUE(with.null_space);
  EXPECT_FALSE(without.null_space);
  EXPECT_LT(with.max_position_error, 1e-6) << with.brief_report();
  EXPECT_LT(with.max_orientation_error, 1e-6) << with.brief_report();
  EXPECT_LT(without.max_position_error, 1e-6) << without.brief_report();
  EXPECT_LT(without.max_orientation_error, 1e-6) << without.brief_report();
  // Both runs follow the same poses, so the difference in margin is the self-motion's.
  EXPECT_GT(with.min_joint_limit_margin, without.min_joint_limit_margin + 1e-3)
      << "with: " << with.brief_report() << "\nwithout: " << without.brief_report();
  EXPECT_DOUBLE_EQ(with.min_joint_limit_margin, with.min_margin.minCoeff());
  EXPECT_FALSE(with.limits_violated);
  // The self-motion changes the configuration, not the tool's pose.
  EXPECT_GT((with.samples.back().q - without.samples.back().q).norm(), 1e-3);
}

TEST(ChainClik, SecondOrderOffThePathFollowsTheClosedFormErrorDynamics) {
  // Started at rest 0.05 rad off the path (joint by joint), the position rows obey
  // ë + K_D ė + K_P e = 0 exactly (J square and invertible, ė(0) = ṗ_d(0) = 0), so with
  // K_P = 2500, K_D = 100 (critical damping, ω = 50/s): |e(t)| = |e(0)| (1 + 50 t) e^{−50 t}.
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  Vector<double, 6> q0 = start_on(ur5(), path, kUr5A);
  q0.array() += 0.05;
  ChainClikSettings s;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, q0, kDuration, 0.001);
  ASSERT_TRUE(r.finite);
  const double e0 = r.samples[0].position_error, o0 = r.samples[0].orientation_error;
  ASSERT_GT(e0, 1e-2);
  ASSERT_GT(o0, 1e-2);
  for (int k : {20, 50, 100, 200}) {
    const double t = r.samples[k].t;
    const double expected = e0 * (1 + 50 * t) * std::exp(-50 * t);
    // RK4 at 1 ms on ω = 50/s: relative error ~ (ω h)⁴ / 120 ~ 5e-8; 1e-4 is generous.
    EXPECT_NEAR(r.samples[k].position_error, expected, 1e-4 * expected + 1e-12) << "t = " << t;
  }
  // The orientation rows: ė_O ≈ ½ (ω_d − ω) for small errors (Siciliano eq. 3.89), so
  // ë_O + K_D ė_O + (K_P/2) e_O ≈ 0 (ė_O(0) = 0): overdamped, poles s = −50 ± √1250, and
  // |e_O| ≈ sin(θ/2) ≈ θ/2. The angle follows that linear closed form to a few per cent
  // (the θ₀ ≈ 0.2 rad error is not infinitesimal).
  const double s1 = -50 + std::sqrt(1250.0), s2 = -50 - std::sqrt(1250.0);
  for (int k : {50, 100, 200}) {
    const double t = r.samples[k].t;
    const double expected = o0 * (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s2 - s1);
    EXPECT_NEAR(r.samples[k].orientation_error, expected, 0.05 * expected) << "t = " << t;
  }
  double late = 0.0;
  for (std::size_t k = 1000; k < r.samples.size(); ++k) late = std::max(late, r.samples[k].orientation_error);
  EXPECT_LT(late, 1e-6);
}

TEST(ChainClik, FirstOrderErrorDecaysAtTheGain) {
  // First order: J q̇ = v_d + K e gives ė_P = −K e_P exactly, |e_P(t)| = |e_P(0)| e^{−K t}; a
  // higher gain decays faster, and on the path the error stays bounded (RK4's only).
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  const Vector<double, 6> on = start_on(ur5(), path, kUr5A);
  Vector<double, 6> off = on;
  off.array() += 0.05;
  ChainClikSettings s;
  s.order = 1;
  for (double K : {50.0, 200.0}) {
    s.gain = K;
    const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, off, kDuration, 0.001);
    ASSERT_TRUE(r.finite);
    const double e0 = r.samples[0].position_error;
    for (int k : {10, 20, 40}) {
      const double t = r.samples[k].t;
      // RK4 at h K ≤ 0.2: per-step relative error (hK)⁵/120 < 3e-6; 1e-3 is generous.
      EXPECT_NEAR(r.samples[k].position_error / e0, std::exp(-K * t), 1e-3 * std::exp(-K * t)) << "K = " << K;
    }
    EXPECT_LT(r.samples[1000].orientation_error, 1e-6) << "K = " << K;
    // q̈ of a first-order sample is the derivative of q̇ along the run.
    const auto& a = r.samples[600];
    const auto& b = r.samples[601];
    const auto& c = r.samples[602];
    EXPECT_LT((b.qdd - (c.qd - a.qd) / 0.002).norm(), 1e-3 * (1 + b.qdd.norm())) << "K = " << K;
  }
  s.gain = 500;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, on, kDuration, 0.01);
  EXPECT_LT(r.max_position_error, 1e-6) << r.brief_report();
  EXPECT_LT(r.max_orientation_error, 1e-6) << r.brief_report();
}

TEST(ChainClik, Ur5PositionTaskIsRedundantAndAccurate) {
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  const Vector<double, 6> q0 = start_on(ur5(), path, kUr5A);
  ChainClikSettings s;
  s.task = TaskKind::kPosition;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, q0, kDuration, 0.01);
  ASSERT_TRUE(r.finite);
  EXPECT_EQ(r.redundancy, 3);
  EXPECT_TRUE(r.null_space);
  EXPECT_LT(r.max_position_error, 1e-6) << r.brief_report();
  EXPECT_EQ(r.max_orientation_error, 0.0);  // not part of the task
}

TEST(ChainClik, Ur5PositionYawTaskOnATiltedToolIsAccurate) {
  // The UR5's tool x axis is not horizontal along this path (|x_z| up to ~0.5), so the yaw
  // rate is not ω_z: the yaw row nᵀ J_O keeps the yaw error at RK4's level.
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  double tilt = 0.0;
  for (double t = 0; t < 2.0; t += 0.1) tilt = std::max(tilt, std::abs(path.evaluate(t).R(2, 0)));
  ASSERT_GT(tilt, 0.1);
  const Vector<double, 6> q0 = start_on(ur5(), path, kUr5A, TaskKind::kPositionYaw);
  ChainClikSettings s;
  s.task = TaskKind::kPositionYaw;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, q0, kDuration, 0.01);
  ASSERT_TRUE(r.finite);
  EXPECT_EQ(r.redundancy, 2);
  EXPECT_LT(r.max_position_error, 1e-6) << r.brief_report();
  EXPECT_LT(r.max_orientation_error, 1e-6) << r.brief_report();
}

TEST(ChainClik, YawRowIsTheDerivativeOfTheYaw) {
  // nᵀ J_O = ∂φ/∂q and the row's J̇q̇ term: φ̈ = J_φ q̈ + (J̇q̇)_φ, against central
  // differences of φ(q(t)) along q(t) = q + t q̇ + t²/2 q̈ (h = 1e-4: error ~1e-8).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseSample none;
  auto yaw = [&](const Vector<double, 6>& q) { return chain_clik_detail::yaw_of(ur5().tool_pose(q).rotation); };
  for (int c = 0; c < 10; ++c) {
    Vector<double, 6> q, qd, qdd;
    for (int i = 0; i < 6; ++i) q(i) = kUr5A(i) + u(rng), qd(i) = u(rng), qdd(i) = u(rng);
    const auto tt = chain_clik_detail::task_terms<4>(ur5(), none, q, qd, true);
    const double h = 1e-4;
    auto at = [&](double t) { return yaw(Vector<double, 6>(q + t * qd + 0.5 * t * t * qdd)); };
    const double wrap = 2 * kPi;
    const double d1 = std::remainder(at(h) - at(-h), wrap) / (2 * h);
    const double d2 = (std::remainder(at(h) - at(0), wrap) + std::remainder(at(-h) - at(0), wrap)) / (h * h);
    EXPECT_NEAR(tt.J.row(3).dot(qd), d1, 1e-6) << "case " << c;
    EXPECT_NEAR(tt.J.row(3).dot(qdd) + tt.Jdqd(3), d2, 1e-4) << "case " << c;
  }
}

TEST(ChainClik, QuaternionErrorIsTheSineOfHalfTheReportedAngle) {
  // For R_d = Exp(δ â) R: e_O = sin(δ/2) â (Siciliano §3.7.3) and the reported orientation
  // error is δ (the angle of R_dᵀR), for δ up to near π (the hemisphere choice keeps δ ≤ π).
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vector<double, 6> q = kUr5A, qd = Vector<double, 6>::Zero();
  const Eigen::Matrix3d R = ur5().tool_pose(q).rotation;
  for (int c = 0; c < 20; ++c) {
    const Eigen::Vector3d a = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double delta = c == 0 ? 1e-7 : 3.1 * u(rng);
    PoseSample x;
    x.R = rotation_exp<double>(Eigen::Vector3d(delta * a)) * R;
    x.p = ur5().tool_pose(q).position;
    const auto tt = chain_clik_detail::task_terms<6>(ur5(), x, q, qd, false);
    EXPECT_NEAR(tt.orientation_error, delta, 1e-9) << "case " << c;
    EXPECT_LT((tt.e.tail<3>() - std::sin(delta / 2) * a).norm(), 1e-12) << "case " << c;
    EXPECT_LT(tt.position_error, 1e-15);
  }
}

TEST(ChainClik, SetpointTableHoldsTheClikLawAtEveryStage) {
  // Panda, pose task, null space on: every stage setpoint satisfies the second-order law,
  // written out here from the model and the path (J q̈ + J̇q̇ = a on the task rows, and the
  // null-space part of q̈ is (I − J⁺J)(k_0 ∇w − k_v q̇)); the nodes are the CLIK's run; the
  // substeps tile [0, T] and stop at every breakpoint; task_poses[k] is the path at k h.
  const PosePath path = path_through(panda(), kPandaA, kPandaDq);
  const Vector<double, 7> q0 = start_on(panda(), path, kPandaA);
  ChainClikSettings s;
  const double h = 2e-3, T = 2.0;
  const SetpointTable<7> table = chain_clik_setpoint_table(panda(), path, s, q0, T, h);
  ASSERT_EQ(table.steps, 1000);
  ASSERT_EQ(table.nodes.size(), 1001u);
  ASSERT_EQ(table.task_poses.size(), 1001u);
  EXPECT_TRUE(table.task_nodes.empty());
  s.step = h;
  const ChainClikResult<7> run = run_chain_clik(panda(), path, s, q0, T, h);
  for (int k = 0; k <= table.steps; k += 50) {
    EXPECT_EQ(table.nodes[k].q, run.samples[k].q) << k;
    EXPECT_EQ(table.nodes[k].qd, run.samples[k].qd) << k;
    const PoseSample x = path.evaluate(k * h);
    EXPECT_EQ(table.task_poses[k].position, x.p) << k;
    EXPECT_EQ(table.task_poses[k].rotation, x.R) << k;
  }
  // Tiling and breakpoints.
  double t_end = 0.0;
  std::vector<double> starts;
  for (const auto& sub : table.substeps) {
    EXPECT_NEAR(sub.t, t_end, 1e-12);
    t_end = sub.t + sub.h;
    starts.push_back(sub.t);
  }
  EXPECT_NEAR(t_end, T, 1e-12);
  for (double b : path.breakpoints()) {
    if (b <= 0.0 || b >= T) continue;
    bool found = false;
    for (double t : starts) found = found || std::abs(t - b) < 1e-12;
    EXPECT_TRUE(found) << "no substep starts at the breakpoint " << b;
  }
  EXPECT_GT(table.substeps.size(), static_cast<std::size_t>(table.steps));
  // The law, stage by stage, independently of the library's task code.
  const JointLimits<7>& L = panda().joint_limits();
  double worst_task = 0.0, worst_null = 0.0;
  for (std::size_t i = 0; i < table.substeps.size(); i += 37) {
    const auto& sub = table.substeps[i];
    for (int st = 0; st < 4; ++st) {
      const JointSetpoint<7>& sp = sub.stage[st];
      const PoseSample x = path.evaluate(rk4_stage_time(sub.t, sub.h, st));
      const FramePose<double> pose = panda().tool_pose(sp.q);
      const Matrix<double, 6, 7> J = panda().geometric_jacobian(sp.q);
      const Vector<double, 6> Jdqd = panda().jacobian_derivative_times_qd(sp.q, sp.qd);
      const Eigen::Quaterniond Qd(x.R), Q(pose.rotation);
      Eigen::Quaterniond E = Qd * Q.conjugate();  // e_O = vector part of Q_d Q⁻¹, η ≥ 0
      if (E.w() < 0) E.coeffs() = -E.coeffs();
      Vector<double, 6> e, v, a;
      e << x.p - pose.position, E.vec();
      v << x.v, x.w;
      a << x.a, x.wd;
      const Vector<double, 6> target = a + 100.0 * (v - J * sp.qd) + 2500.0 * e - Jdqd;
      worst_task = std::max(worst_task, (J * sp.qdd - target).norm() / (1.0 + target.norm()));
      // Null-space component: (I − J⁺J) q̈ = (I − J⁺J)(k_0 ∇w − k_v q̇).
      const Matrix<double, 7, 6> Jp = J.transpose() * (J * J.transpose()).inverse();
      const Matrix<double, 7, 7> P = Matrix<double, 7, 7>::Identity() - Jp * J;
      Vector<double, 7> grad;
      for (int j = 0; j < 7; ++j) {
        const double range = L.upper[j] - L.lower[j];
        grad(j) = -(sp.q(j) - 0.5 * (L.upper[j] + L.lower[j])) / (7.0 * range * range);
      }
      const Vector<double, 7> z = s.null_space_gain * grad - s.null_space_damping * sp.qd;
      worst_null = std::max(worst_null, (P * sp.qdd - P * z).norm() / (1.0 + z.norm()));
    }
  }
  EXPECT_LT(worst_task, 1e-9);
  EXPECT_LT(worst_null, 1e-9);
}

TEST(ChainClik, DivergenceIsANumericalFailureNamingTheKeys) {
  // RK4 on ë + K_D ė + K_P e = 0 is unstable for step · sqrt(K_P) beyond ~2.8: 0.01 · 1000.
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  Vector<double, 6> q0 = start_on(ur5(), path, kUr5A);
  q0.array() += 0.05;
  ChainClikSettings s;
  s.kp_position = s.kp_orientation = 1e6;
  s.kd_position = s.kd_orientation = 2e3;
  try {
    chain_clik_setpoint_table(ur5(), path, s, q0, 2.0, 0.01);
    FAIL() << "no NumericalFailure";
  } catch (const NumericalFailure& e) {
    const std::string m = e.what();
    for (const char* key : {"clik.kp", "clik.kd", "simulation.step", "t = "})
      EXPECT_NE(m.find(key), std::string::npos) << m;
  }
  s = ChainClikSettings{};
  s.kp_position = s.kp_orientation = 1e6;
  s.kd_position = s.kd_orientation = 2e3;
  s.step = 0.01;
  const ChainClikResult<6> r = run_chain_clik(ur5(), path, s, q0, 2.0, 0.01);
  EXPECT_FALSE(r.finite);
  EXPECT_NE(r.brief_report().find("DIVERGED"), std::string::npos);
}

TEST(ChainClik, BadSettingsAreErrorsNamingTheKey) {
  const PosePath path = path_through(ur5(), kUr5A, kUr5Dq);
  auto message = [&](ChainClikSettings s, double output = 0.01) {
    try {
      run_chain_clik(ur5(), path, s, kUr5A, 0.1, output);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no Error");
  };
  ChainClikSettings s;
  s.order = 3;
  EXPECT_NE(message(s).find("order = 3"), std::string::npos) << message(s);
  s = {};
  s.kd_orientation = -1;
  EXPECT_NE(message(s).find("kd_orientation = -1"), std::string::npos) << message(s);
  s = {};
  EXPECT_NE(message(s, 0.0015).find("whole multiple"), std::string::npos) << message(s, 0.0015);
  // A 6-row task on a 4-joint chain (checked before any integration).
  try {
    chain_clik_detail::check_settings(ChainClikSettings{}, 4);
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("6 rows"), std::string::npos) << e.what();
  }
}

TEST(ChainClik, NoAllocationPerStep) {
  // The allocations of a run do not depend on its length (the breakpoint list is made once).
  const PosePath path = path_through(panda(), kPandaA, kPandaDq);
  const Vector<double, 7> q0 = start_on(panda(), path, kPandaA);
  ChainClikSettings s;
  auto count = [&](double duration) {
    g_allocations = 0;
    g_counting = true;
    double sink = 0.0;
    integrate_chain_clik(
        panda(), path, s, q0, duration,
        [&](int, const ChainClikSample<7>& x) {
          sink += x.position_error;
          return true;
        },
        [&](double, double, const std::array<JointSetpoint<7>, 4>& st) { sink += st[3].qdd(0); });
    g_counting = false;
    EXPECT_TRUE(std::isfinite(sink));
    return g_allocations.load();
  };
  const long short_run = count(0.2), long_run = count(2.0);
  EXPECT_EQ(short_run, long_run);
  EXPECT_LE(long_run, 8);  // the breakpoint list: 8 entries pushed back, 4 growths
}

}  // namespace
}  // namespace robotune
