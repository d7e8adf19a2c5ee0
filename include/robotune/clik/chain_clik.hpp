#pragma once
//! Closed-loop inverse kinematics for any serial chain on a 3-, 4- or 6-row task (issue 13
//! item 3), with the geometric Jacobian J (rows vx vy vz ωx ωy ωz, base frame) and the
//! quaternion orientation error of Siciliano et al., *Robotics*, §3.7.3
//! (`../shared/spec/orientation-path.md`). With the task rows selected by TaskKind,
//!
//!   e = [p_d − p; e_O],  e_O = η ε_d − η_d ε − S(ε_d) ε          (pose; e_P only: position)
//!   first order:   q̇ = J† (v_d + K e) + (I − J†J) k_0 ∇w                   (Siciliano 3.54, 3.91)
//!   second order:  q̈ = J† (a − J̇q̇) + (I − J†J) (k_0 ∇w − k_v q̇),
//!                  a = [p̈_d + K_D,p (ṗ_d − J_P q̇) + K_P,p e_P; ω̇_d + K_D,o (ω_d − J_O q̇) + K_P,o e_O]
//!
//! the null-space terms only for a redundant chain (N > task rows) with null_space on, and
//! w(q) = −(1/2N) Σ ((q_i − q̄_i)/(q_max,i − q_min,i))² (Siciliano eq. 3.57; a joint without
//! finite limits adds nothing).
//!
//! J† is the damped least-squares inverse J† = Jᵀ (J Jᵀ + λ² I)⁻¹ with λ² = 0 (the plain
//! pseudo-inverse) while the smallest singular value σ_min of the task Jacobian is at least
//! `singularity_threshold`, and λ² = damping · (1 − (σ_min/threshold)²) below it.
//!
//! position_yaw: the yaw is φ = atan2(R₂₁, R₁₁) (R(1,0), R(0,0)), the heading of the tool's x
//! axis x = R e₁ in the base xy plane, the SCARA's φ. Its rate is φ̇ = nᵀω with
//! n(x) = (−x_z x_x / s, −x_z x_y / s, 1), s = x_x² + x_y² (differentiate atan2 with ẋ = ω × x):
//! the ωz row exactly when x_z = 0 (a tool x axis in the base xy plane, the SCARA), and the row
//! that keeps the yaw error exact on a tilted tool otherwise. The task row is nᵀ J_O, its
//! J̇q̇ term nᵀ (J̇q̇)_O + ṅᵀ ω, the desired rates φ̇_d = n_dᵀ ω_d and φ̈_d = n_dᵀ ω̇_d + ṅ_dᵀ ω_d
//! from the orientation path; the error is wrap(φ_d − φ) ∈ (−π, π]. The yaw is undefined
//! where the tool's x axis is vertical (s = 0).
//!
//! Integration: classical RK4 at `step` on q (first order) or (q, q̇) (second order) from
//! rest, the grid steps split at the path's breakpoints (for_each_substep, rk4_stage_time of
//! clik.hpp), where p̈_d and ω̇_d jump: splitting keeps fourth order, which is what makes the
//! errors reach 1e-6 and below. Every size is fixed for a fixed N (Matrix<double, M, N> with M
//! the task rows as a template argument): no allocation per step.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "robotune/clik/clik.hpp"
#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/clik/numerical_ik.hpp"
#include "robotune/clik/substep_grid.hpp"
#include "robotune/clik/task_kind.hpp"
#include "robotune/error.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/model/model.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/orientation_path.hpp"
#include "robotune/trajectory/rotation.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! The desired tool motion at one instant, base frame.
struct PoseSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   //!< p_d [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();   //!< ṗ_d [m/s]
  Eigen::Vector3d a = Eigen::Vector3d::Zero();   //!< p̈_d [m/s²]
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  //!< R_d (tool axes in the base frame)
  Eigen::Vector3d w = Eigen::Vector3d::Zero();   //!< ω_d [rad/s]
  Eigen::Vector3d wd = Eigen::Vector3d::Zero();  //!< ω̇_d [rad/s²]
};

//! A position path and the orientation path that shares its timing (built from it).
class PosePath {
 public:
  PosePath() = default;
  //! An Error when the two do not have the same number of segments (the orientation path
  //! must be built with `position` as its timing).
  PosePath(ViaPointPath<3> position, OrientationPath orientation)
      : position_(std::move(position)), orientation_(std::move(orientation)) {
    if (orientation_.segment_count() != position_.segment_count()) {
      std::ostringstream s;
      s << "pose path: the orientation path has " << orientation_.segment_count()
        << " segments and the position path " << position_.segment_count()
        << " (build the orientation path with the position path as its timing)";
      throw Error(s.str());
    }
  }

  PoseSample evaluate(double t) const {
    const PathSample<3> x = position_.evaluate(t);
    const OrientationSample o = orientation_.evaluate(t);
    PoseSample s;
    s.p = x.position;
    s.v = x.velocity;
    s.a = x.acceleration;
    s.R = o.rotation;
    s.w = o.angular_velocity;
    s.wd = o.angular_acceleration;
    return s;
  }
  //! The position path's breakpoints: the orientation segments share its timing, so its
  //! acceleration jumps at the same instants.
  std::vector<double> breakpoints() const { return position_.breakpoints(); }
  double arrival_time() const { return position_.arrival_time(); }
  const ViaPointPath<3>& position() const { return position_; }
  const OrientationPath& orientation() const { return orientation_; }

 private:
  ViaPointPath<3> position_;
  OrientationPath orientation_;
};

//! Settings of the chain CLIK.
struct ChainClikSettings {
  TaskKind task = TaskKind::kPose;
  int order = 2;                        //!< 1 (q̇ = J†(v_d + K e)) or 2
  double gain = 500;                    //!< first-order K [1/s]
  double kp_position = 2500;            //!< K_P,p [1/s²]
  double kd_position = 100;             //!< K_D,p [1/s]
  double kp_orientation = 2500;         //!< K_P,o [1/s²] (also the yaw row's)
  double kd_orientation = 100;          //!< K_D,o [1/s]
  double step = 1e-3;                   //!< RK4 step [s]
  double damping = 1e-4;                //!< largest λ² of the damped least-squares inverse [m² or rad²]
  double singularity_threshold = 1e-2;  //!< σ_min of the task Jacobian below which DLS ramps in
  bool null_space = true;               //!< joint-limit avoidance in the null space when redundant
  //! k_0 on ∇w [1/s (first order), 1/s² (second)]. ∇w_i = (q̄_i − q_i)/(N Δ_i²) is small
  //! (1/235 per rad on the Panda's 5.8 rad joints), so k_0 = 5000 gives a null-space stiffness
  //! k_0/(N Δ²) ≈ 21/s², and with k_v = 20 a slowest pole ≈ 1/s: the self-motion acts within
  //! a path of seconds. With k_0 = 50, k_v = 10 (time constant ≈ 50 s) the Panda path of
  //! tests/test_chain_clik.cpp ended with a smaller margin (0.46 rad) than without the term (0.71).
  double null_space_gain = 5000.0;
  double null_space_damping = 20.0;     //!< k_v [1/s]: −k_v q̇ in the null space (second order)
};

//! The CLIK's state at one grid node.
template <int N>
struct ChainClikSample {
  double t = 0.0;                                  //!< [s]
  Vector<double, N> q = Vector<double, N>::Zero();    //!< [rad or m]
  Vector<double, N> qd = Vector<double, N>::Zero();   //!< q̇
  //! q̈: the second-order law's; for first order the central difference of q̇(t, q) along
  //! the motion over ±1e-6 s (the law's rate, null-space and damping included).
  Vector<double, N> qdd = Vector<double, N>::Zero();
  double position_error = 0.0;     //!< |p_d − p| [m]
  //! pose task: the angle of R_dᵀR [rad] (not the norm of e_O); position_yaw: |wrap(φ_d − φ)|;
  //! position: 0 (the orientation is not part of the task).
  double orientation_error = 0.0;
};

//! A chain CLIK run.
template <int N>
struct ChainClikResult {
  std::vector<ChainClikSample<N>> samples;  //!< one every output_step
  double max_position_error = 0;            //!< max over the grid nodes [m]
  double max_orientation_error = 0;         //!< max over the grid nodes [rad]
  //! Smallest distance to a joint limit over the run, per joint [rad or m] (+inf without limits).
  Vector<double, N> min_margin = Vector<double, N>::Constant(std::numeric_limits<double>::infinity());
  double min_joint_limit_margin = std::numeric_limits<double>::infinity();  //!< min of min_margin
  bool limits_violated = false;  //!< some joint left its limits (by more than 1e-9)
  int violation_joint = -1;      //!< the first to (0-based)
  double violation_time = 0;     //!< when it did [s]
  int damped_steps = 0;          //!< grid steps in which some stage used λ² > 0
  bool finite = true;            //!< false when the run produced NaN or Inf (it stops there)
  int redundancy = 0;            //!< N − task rows
  TaskKind task = TaskKind::kPose;
  bool null_space = false;       //!< the null-space motion was applied (redundant and on)

  std::string brief_report() const {
    std::ostringstream s;
    s << "chain CLIK (" << task_kind_name(task) << " task, redundancy " << redundancy
      << (redundancy > 0 ? (null_space ? ", null-space joint-limit avoidance" : ", no null-space motion") : "")
      << "): " << samples.size() << " samples, max position error " << max_position_error
      << " m, max orientation error " << max_orientation_error << " rad, min joint-limit margin "
      << min_joint_limit_margin;
    int worst = -1;
    for (int i = 0; i < min_margin.size(); ++i)
      if (worst < 0 || min_margin(i) < min_margin(worst)) worst = i;
    if (worst >= 0 && std::isfinite(min_joint_limit_margin)) s << " (joint " << worst + 1 << ")";
    if (limits_violated)
      s << ", joint " << violation_joint + 1 << " left its limits at t = " << violation_time << " s";
    if (damped_steps > 0) s << ", " << damped_steps << " damped steps";
    if (!finite) s << ", DIVERGED (non-finite state)";
    return s.str();
  }
};

namespace chain_clik_detail {

//! n(x) of the yaw rate φ̇ = nᵀω (see the header) and its rate ṅ for ẋ = ω × x.
inline void yaw_row(const Eigen::Vector3d& x, const Eigen::Vector3d& w, Eigen::Vector3d* n,
                    Eigen::Vector3d* n_dot) {
  const Eigen::Vector3d xd = w.cross(x);
  const double s = x(0) * x(0) + x(1) * x(1);
  const double s_dot = 2.0 * (x(0) * xd(0) + x(1) * xd(1));
  *n = Eigen::Vector3d(-x(2) * x(0) / s, -x(2) * x(1) / s, 1.0);
  for (int i = 0; i < 2; ++i)
    (*n_dot)(i) = -(xd(2) * x(i) + x(2) * xd(i)) / s + x(2) * x(i) * s_dot / (s * s);
  (*n_dot)(2) = 0.0;
}

inline double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

//! The task quantities at (t, q, q̇): J (M × N), J̇q̇, e, the desired rate v_d and its
//! rate a_d (the task rows of [ṗ_d; ω_d] and [p̈_d; ω̇_d], the yaw row's as in the header).
template <int M, int N>
struct TaskTerms {
  Matrix<double, M, N> J;
  Vector<double, M> Jdqd, e, v_d, a_d;
  double position_error = 0.0, orientation_error = 0.0;
};

template <int M, class Model>
TaskTerms<M, Model::kDof> task_terms(const Model& model, const PoseSample& xd,
                                     const Vector<double, Model::kDof>& q,
                                     const Vector<double, Model::kDof>& qd, bool with_jdqd) {
  constexpr int N = Model::kDof;
  static_assert(M == 3 || M == 4 || M == 6, "task rows are 3, 4 or 6");
  TaskTerms<M, N> out;
  const FramePose<double> pose = model.tool_pose(q);
  const Matrix<double, 6, N> J6 = model.geometric_jacobian(q);
  Vector<double, 6> h6 = Vector<double, 6>::Zero();
  if (with_jdqd) h6 = model.jacobian_derivative_times_qd(q, qd);
  out.J.template topRows<3>() = J6.template topRows<3>();
  out.Jdqd.template head<3>() = h6.template head<3>();
  out.e.template head<3>() = xd.p - pose.position;
  out.v_d.template head<3>() = xd.v;
  out.a_d.template head<3>() = xd.a;
  out.position_error = out.e.template head<3>().norm();
  if constexpr (M == 6) {
    out.J.template bottomRows<3>() = J6.template bottomRows<3>();
    out.Jdqd.template tail<3>() = h6.template tail<3>();
    UnitQuaternion<double> Qd = unit_quaternion<double>(xd.R);
    const UnitQuaternion<double> Q = unit_quaternion<double>(pose.rotation);
    continue_hemisphere(Qd, Q);  // the shorter way round: δ ∈ [0, π]
    out.e.template tail<3>() = orientation_error(Qd, Q);
    out.v_d.template tail<3>() = xd.w;
    out.a_d.template tail<3>() = xd.wd;
    out.orientation_error = rotation_log(Eigen::Matrix3d(xd.R.transpose() * pose.rotation)).norm();
  } else if constexpr (M == 4) {
    const Matrix<double, 3, N> J_O = J6.template bottomRows<3>();
    const Eigen::Vector3d w = J_O * qd;
    Eigen::Vector3d n, n_dot, n_d, n_d_dot;
    yaw_row(pose.rotation.col(0), w, &n, &n_dot);
    yaw_row(xd.R.col(0), xd.w, &n_d, &n_d_dot);
    out.J.row(3) = n.transpose() * J_O;
    out.Jdqd(3) = n.dot(h6.template tail<3>()) + n_dot.dot(w);
    out.e(3) = std::remainder(yaw_of(xd.R) - yaw_of(pose.rotation), 2.0 * kPi);
    out.v_d(3) = n_d.dot(xd.w);
    out.a_d(3) = n_d.dot(xd.wd) + n_d_dot.dot(xd.w);
    out.orientation_error = std::abs(out.e(3));
  }
  return out;
}

//! The damped least-squares inverse of one task Jacobian: x = J† b and the null-space
//! projection (I − J†J) z, with A = J Jᵀ + λ² I factored once.
template <int M, int N>
class DampedInverse {
 public:
  DampedInverse(const Matrix<double, M, N>& J, double threshold, double damping) : J_(J) {
    Matrix<double, M, M> A = J * J.transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix<double, M, M>> eig(A, Eigen::EigenvaluesOnly);
    const double sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
    if (threshold > 0.0 && sigma_min < threshold) {
      const double r = sigma_min / threshold;
      lambda2_ = damping * (1.0 - r * r);
      A.diagonal().array() += lambda2_;
    }
    ldlt_.compute(A);
  }
  Vector<double, N> solve(const Vector<double, M>& b) const { return J_.transpose() * ldlt_.solve(b); }
  //! (J Jᵀ + λ² I)⁻¹ b, the factor solve applies Jᵀ to.
  Vector<double, M> solve_square(const Vector<double, M>& b) const { return ldlt_.solve(b); }
  Vector<double, N> project_null(const Vector<double, N>& z) const {
    return z - J_.transpose() * ldlt_.solve(Vector<double, M>(J_ * z));
  }
  bool damped() const { return lambda2_ > 0.0; }

 private:
  const Matrix<double, M, N>& J_;
  Eigen::LDLT<Matrix<double, M, M>> ldlt_;
  double lambda2_ = 0.0;
};

//! ∇w of w(q) = −(1/2N) Σ ((q_i − q̄_i)/(q_max,i − q_min,i))²: c_i (q̄_i − q_i), c_i = 1/(N Δ_i²).
template <int N>
struct JointCentring {
  Vector<double, N> centre = Vector<double, N>::Zero(), weight = Vector<double, N>::Zero();
  explicit JointCentring(const JointLimits<N>& limits) {
    for (int i = 0; i < N; ++i) {
      const double lo = limits.lower[i], hi = limits.upper[i];
      if (std::isfinite(lo) && std::isfinite(hi) && hi > lo) {
        centre(i) = 0.5 * (lo + hi);
        weight(i) = 1.0 / (N * (hi - lo) * (hi - lo));
      }
    }
  }
  Vector<double, N> gradient(const Vector<double, N>& q) const {
    return weight.cwiseProduct(centre - q);
  }
};

//! The CLIK law with fixed task rows M.
template <int M, class Model>
class ChainClikLaw {
 public:
  static constexpr int N = Model::kDof;
  using V = Vector<double, N>;

  ChainClikLaw(const Model& model, const PosePath& path, const ChainClikSettings& s)
      : model_(model), path_(path), s_(s), centring_(model.joint_limits()),
        null_space_(s.null_space && N > M && s.null_space_gain + s.null_space_damping > 0.0) {
    for (int r = 0; r < M; ++r) {
      kp_(r) = r < 3 ? s.kp_position : s.kp_orientation;
      kd_(r) = r < 3 ? s.kd_position : s.kd_orientation;
    }
  }
  bool null_space() const { return null_space_; }

  //! q̈ (second order) or q̇ (first order; qd ignored) at (t, q, q̇); `damped` when λ² > 0.
  V rate(double t, const V& q, const V& qd, bool* damped, TaskTerms<M, N>* terms = nullptr) const {
    const PoseSample xd = path_.evaluate(t);
    const TaskTerms<M, N> tt = task_terms<M>(model_, xd, q, qd, s_.order == 2);
    const DampedInverse<M, N> inv(tt.J, s_.singularity_threshold, s_.damping);
    *damped = inv.damped();
    if (terms) *terms = tt;
    if (s_.order == 2) {
      const Vector<double, M> a = tt.a_d + kd_.cwiseProduct(tt.v_d - tt.J * qd) + kp_.cwiseProduct(tt.e);
      V qdd = inv.solve(a - tt.Jdqd);
      if (null_space_)
        qdd += inv.project_null(V(s_.null_space_gain * centring_.gradient(q) - s_.null_space_damping * qd));
      return qdd;
    }
    V out = inv.solve(tt.v_d + s_.gain * tt.e);
    if (null_space_) out += inv.project_null(V(s_.null_space_gain * centring_.gradient(q)));
    return out;
  }

 private:
  const Model& model_;
  const PosePath& path_;
  const ChainClikSettings& s_;
  JointCentring<N> centring_;
  Vector<double, M> kp_, kd_;
  bool null_space_;
};

inline void check_settings(const ChainClikSettings& s, int dof) {
  auto bad = [](const std::string& key, double v, const std::string& limit) {
    std::ostringstream m;
    m << "chain clik: " << key << " = " << v << " " << limit;
    throw Error(m.str());
  };
  if (s.order != 1 && s.order != 2) bad("order", s.order, "must be 1 or 2");
  if (!(s.step > 0.0) || !std::isfinite(s.step)) bad("step", s.step, "must be a finite number > 0 [s]");
  const std::pair<const char*, double> nonneg[] = {
      {"gain", s.gain},
      {"kp_position", s.kp_position},
      {"kd_position", s.kd_position},
      {"kp_orientation", s.kp_orientation},
      {"kd_orientation", s.kd_orientation},
      {"damping", s.damping},
      {"singularity_threshold", s.singularity_threshold},
      {"null_space_gain", s.null_space_gain},
      {"null_space_damping", s.null_space_damping}};
  for (const auto& [key, v] : nonneg)
    if (!(v >= 0.0) || !std::isfinite(v)) bad(key, v, "must be a finite number >= 0");
  if (task_rows(s.task) > dof) {
    std::ostringstream m;
    m << "chain clik: the " << task_kind_name(s.task) << " task has " << task_rows(s.task)
      << " rows and the chain " << dof << " joints (a task needs at least as many joints as rows)";
    throw Error(m.str());
  }
}

//! The integrator (see integrate_chain_clik), with the task rows fixed at M;
//! on_node(k, sample, damped) also gets whether grid step k used the damped inverse.
template <int M, class Model, class OnNode, class OnSubstep>
bool integrate(const Model& model, const PosePath& path, const ChainClikSettings& s,
               const Vector<double, Model::kDof>& q0, double duration, OnNode&& on_node,
               OnSubstep&& on_substep) {
  constexpr int N = Model::kDof;
  using V = Vector<double, N>;
  const ChainClikLaw<M, Model> law(model, path, s);
  const double h = s.step;
  const int steps = step_count(duration, h, "chain clik");
  bool damped = false;
  auto rate = [&](double t, const V& q, const V& qd) -> V {
    bool d = false;
    const V out = law.rate(t, q, qd, &d);
    damped = damped || d;
    return out;
  };
  auto node_sample = [&](int k, const V& q, const V& qd_in) {
    ChainClikSample<N> out;
    out.t = k * h;
    out.q = q;
    TaskTerms<M, N> tt;
    bool d = false;
    if (s.order == 2) {
      out.qd = qd_in;
      out.qdd = law.rate(out.t, q, qd_in, &d, &tt);
    } else {
      out.qd = law.rate(out.t, q, qd_in, &d, &tt);
      constexpr double delta = 1e-6;  // [s]: truncation ~1e-12 |q⃛|, round-off ~1e-10 |q̇|
      bool unused = false;
      out.qdd = (law.rate(out.t + delta, V(q + delta * out.qd), qd_in, &unused) -
                 law.rate(out.t - delta, V(q - delta * out.qd), qd_in, &unused)) / (2.0 * delta);
    }
    out.position_error = tt.position_error;
    out.orientation_error = tt.orientation_error;
    return std::make_pair(out, d);
  };

  V q = q0, qd = V::Zero();
  {
    const auto [first, d] = node_sample(0, q, qd);
    if (!on_node(0, first, d)) return law.null_space();
  }
  std::array<JointSetpoint<N>, 4> stages;
  bool damped_step = false, stopped = false;
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
  for_each_substep(path.breakpoints(), steps, h, [&](int k, double t, double dt) {
    if (stopped) return;
    damped = false;
    if (s.order == 2) {
      // Stage i: state (q_i, v_i) = (q, q̇) + c_i dt (v_{i−1}, a_{i−1}) and its acceleration a_i.
      V dq = V::Zero(), dv = V::Zero();
      for (int i = 0; i < 4; ++i) {
        stages[i].q = i == 0 ? q : V(q + c[i] * dt * stages[i - 1].qd);
        stages[i].qd = i == 0 ? qd : V(qd + c[i] * dt * stages[i - 1].qdd);
        stages[i].qdd = rate(rk4_stage_time(t, dt, i), stages[i].q, stages[i].qd);
        const double w = (i == 0 || i == 3) ? 1.0 : 2.0;
        dq += w * stages[i].qd;
        dv += w * stages[i].qdd;
      }
      q += dt / 6.0 * dq;
      qd += dt / 6.0 * dv;
    } else {
      V dq = V::Zero();
      for (int i = 0; i < 4; ++i) {
        stages[i].q = i == 0 ? q : V(q + c[i] * dt * stages[i - 1].qd);
        stages[i].qd = rate(rk4_stage_time(t, dt, i), stages[i].q, qd);
        stages[i].qdd = V::Zero();
        dq += ((i == 0 || i == 3) ? 1.0 : 2.0) * stages[i].qd;
      }
      q += dt / 6.0 * dq;
    }
    damped_step = damped_step || damped;
    on_substep(t, dt, stages);
    if (t + dt >= (k + 1) * h - 1e-9 * h) {  // the substep that closes grid step k
      const bool finite = q.allFinite() && qd.allFinite();
      ChainClikSample<N> sample;
      if (finite) {
        sample = node_sample(k + 1, q, qd).first;
      } else {  // on_node sees the non-finite state, so that a run reports its divergence
        sample.t = (k + 1) * h;
        sample.q = q;
        sample.qd = qd;
        sample.qdd = V::Constant(std::numeric_limits<double>::quiet_NaN());
        sample.position_error = sample.orientation_error = std::numeric_limits<double>::quiet_NaN();
      }
      const bool go_on = on_node(k + 1, sample, damped_step) && finite;
      damped_step = false;
      stopped = !go_on;
    }
  });
  return law.null_space();
}

template <class Model, class OnNode, class OnSubstep>
bool integrate_any(const Model& model, const PosePath& path, const ChainClikSettings& s,
                   const Vector<double, Model::kDof>& q0, double duration, OnNode&& on_node,
                   OnSubstep&& on_substep) {
  constexpr int N = Model::kDof;
  static_assert(N != Eigen::Dynamic, "the chain CLIK needs a fixed joint count (SerialChain<double, N>)");
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  check_settings(s, N);
  if (!q0.allFinite()) throw Error("chain clik: the initial configuration q0 is not finite");
  switch (s.task) {
    case TaskKind::kPosition:
      return integrate<3>(model, path, s, q0, duration, on_node, on_substep);
    case TaskKind::kPositionYaw:
      return integrate<4>(model, path, s, q0, duration, on_node, on_substep);
    case TaskKind::kPose:
      break;
  }
  return integrate<6>(model, path, s, q0, duration, on_node, on_substep);
}

}  // namespace chain_clik_detail

//! Integrates the chain CLIK from q0 (at rest) along `path` over [0, duration] with RK4 at
//! s.step, substeps split at the path's breakpoints. Calls on_node(k, sample) -> bool at
//! every grid node k·step (false stops the run; so does a non-finite state, which on_node
//! sees first), and on_substep(t, h, stages) with the joint state and its rate at the four RK4
//! stages of every substep (a controller integrated on the same substeps needs them; for
//! first order the stages' q̈ is zero). An Error for bad settings or a task with more rows
//! than joints.
template <class Model, class OnNode, class OnSubstep>
void integrate_chain_clik(const Model& m, const PosePath& path, const ChainClikSettings& s,
                          const Vector<double, Model::kDof>& q0, double duration, OnNode&& on_node,
                          OnSubstep&& on_substep) {
  chain_clik_detail::integrate_any(
      m, path, s, q0, duration,
      [&](int k, const ChainClikSample<Model::kDof>& sample, bool) { return on_node(k, sample); },
      on_substep);
}

//! Runs the chain CLIK over [0, duration], storing a sample every `output_step` (a whole
//! multiple of s.step) and the figures of every grid node.
template <class Model>
ChainClikResult<Model::kDof> run_chain_clik(const Model& m, const PosePath& path, const ChainClikSettings& s,
                                            const Vector<double, Model::kDof>& q0, double duration,
                                            double output_step) {
  constexpr int N = Model::kDof;
  chain_clik_detail::check_settings(s, N);
  const int stride = step_count(output_step, s.step, "chain clik output step");
  if (stride < 1 || std::abs(output_step / s.step - stride) > 1e-9) {
    std::ostringstream msg;
    msg << "chain clik: the output step " << output_step << " s must be a whole multiple of the CLIK step "
        << s.step << " s";
    throw Error(msg.str());
  }
  ChainClikResult<N> result;
  result.task = s.task;
  result.redundancy = N - task_rows(s.task);
  result.samples.reserve(static_cast<std::size_t>(duration / output_step + 2));
  const auto& limits = m.joint_limits();
  auto on_node = [&](int k, const ChainClikSample<N>& x, bool damped) {
    if (!x.q.allFinite() || !x.qd.allFinite() || !x.qdd.allFinite()) {
      result.finite = false;
      return false;
    }
    if (damped && k > 0) ++result.damped_steps;
    result.max_position_error = std::max(result.max_position_error, x.position_error);
    result.max_orientation_error = std::max(result.max_orientation_error, x.orientation_error);
    for (int i = 0; i < N; ++i) {
      const double margin = limits.margin(i, x.q(i));
      result.min_margin(i) = std::min(result.min_margin(i), margin);
      if (margin < -1e-9 && !result.limits_violated) {
        result.limits_violated = true;
        result.violation_joint = i;
        result.violation_time = x.t;
      }
    }
    if (k % stride == 0) result.samples.push_back(x);
    return true;
  };
  result.null_space = chain_clik_detail::integrate_any(
      m, path, s, q0, duration, on_node, [](double, double, const std::array<JointSetpoint<N>, 4>&) {});
  result.min_joint_limit_margin = result.min_margin.minCoeff();
  return result;
}

//! Setpoints for a simulation at `step` from the second-order chain CLIK (order and step of
//! `s` are replaced): nodes, substeps (the four RK4 stage setpoints of each, the augmented
//! RK4 scheme of clik_setpoint_table), and task_poses[k] = {R_d(k h), p_d(k h)}; task_nodes
//! stays empty (a chain's task is a pose, not an N-vector). A NumericalFailure naming the
//! time and the keys when the CLIK diverges.
template <class Model>
SetpointTable<Model::kDof> chain_clik_setpoint_table(const Model& m, const PosePath& path, ChainClikSettings s,
                                                     const Vector<double, Model::kDof>& q0, double duration,
                                                     double step) {
  constexpr int N = Model::kDof;
  s.order = 2;
  s.step = step;
  SetpointTable<N> table;
  table.step = step;
  table.steps = step_count(duration, step, "chain clik setpoints");
  table.nodes.reserve(static_cast<std::size_t>(table.steps) + 1);
  table.task_poses.reserve(static_cast<std::size_t>(table.steps) + 1);
  table.substeps.reserve(static_cast<std::size_t>(table.steps) + 4 * path.breakpoints().size());
  int node = 0;
  integrate_chain_clik(
      m, path, s, q0, duration,
      [&](int k, const ChainClikSample<N>& x) {
        if (!x.q.allFinite() || !x.qd.allFinite() || !x.qdd.allFinite()) return false;
        table.nodes.push_back({x.q, x.qd, x.qdd});
        const PoseSample d = path.evaluate(k * step);
        table.task_poses.push_back(FramePose<double>{d.R, d.p});
        node = k;
        return true;
      },
      [&](double t, double h, const std::array<JointSetpoint<N>, 4>& stages) {
        table.substeps.push_back({t, h, node, stages});
      });
  if (static_cast<int>(table.nodes.size()) != table.steps + 1) {
    std::ostringstream msg;
    msg << "the second-order chain CLIK that makes the setpoints diverged at t = "
        << (table.nodes.empty() ? 0.0 : (table.nodes.size() - 1) * step) << " s with the step " << step
        << " s (simulation.step) and K_P = " << std::max(s.kp_position, s.kp_orientation)
        << ", K_D = " << std::max(s.kd_position, s.kd_orientation)
        << " (clik.kp, clik.kd): RK4 needs step * sqrt(K_P) well below 2";
    throw NumericalFailure(msg.str());
  }
  return table;
}

namespace chain_clik_detail {

// The ik setpoint at time t with the task rows fixed at M, the IK started from `start`.
template <int M, class Model>
JointSetpoint<Model::kDof> ik_setpoint_at(const Model& m, const PosePath& path, const ChainClikSettings& s, double t,
                                          const Vector<double, Model::kDof>& start) {
  constexpr int N = Model::kDof;
  const PoseSample xd = path.evaluate(t);
  IkTarget target;
  target.position = xd.p;
  target.rotation = xd.R;
  target.yaw = yaw_of(xd.R);
  IkSettings ik;
  ik.task = s.task;
  ik.null_space_gain = 0.0;  // the nearest solution to the start: the minimum-norm correction
  const IkSolution<N> sol = solve_inverse_kinematics(m, target, start, ik);
  if (!sol.converged) {
    std::ostringstream msg;
    msg << "the numerical IK that makes the ik setpoints found no solution at t = " << t << " s (p_d = ["
        << xd.p.transpose() << "] m) from the previous sample's configuration: " << sol.message
        << "; the CLIK setpoints (controller.setpoints: clik) cross such places with damped least squares";
    throw NumericalFailure(msg.str());
  }
  const Vector<double, N> zero = Vector<double, N>::Zero(m.dof());
  const TaskTerms<M, N> rates = task_terms<M>(m, xd, sol.q, zero, false);
  const DampedInverse<M, N> inv(rates.J, s.singularity_threshold, s.damping);
  JointSetpoint<N> out;
  out.q = sol.q;
  const Vector<double, M> y = inv.solve_square(rates.v_d);  // q̇ = Jᵀ y
  out.qd = rates.J.transpose() * y;
  const TaskTerms<M, N> accel = task_terms<M>(m, xd, sol.q, out.qd, true);
  out.qdd = inv.solve(Vector<double, M>(accel.a_d - accel.Jdqd));
  if (m.dof() > M) {
    // d/dt (J†v) = J†(a − J̇q̇) + (I − J†J) J̇ᵀ (J Jᵀ)⁻¹ v: the null-space part of the rate
    // of the minimum-norm velocity, with J̇ = dJ/dq · q̇ by a central difference along q̇ and
    // (J Jᵀ)⁻¹ v the y of q̇ = Jᵀ y (damped as J† is, below the singularity threshold).
    const double eps = 1e-6 / std::max(1.0, out.qd.norm());
    const Matrix<double, M, N> J_dot =
        (task_terms<M>(m, xd, Vector<double, N>(sol.q + eps * out.qd), zero, false).J -
         task_terms<M>(m, xd, Vector<double, N>(sol.q - eps * out.qd), zero, false).J) /
        (2.0 * eps);
    out.qdd += inv.project_null(Vector<double, N>(J_dot.transpose() * y));
  }
  return out;
}

// The IK's start at t ∈ [t_k, t_k + h]: node k's setpoint carried by its rates (a second-order
// Taylor step). On a redundant arm the IK adds the minimum-norm correction to it, so the
// positions follow the minimum-norm flow q̇ = J†v with a local error of the third order.
template <int N>
Vector<double, N> predicted(const JointSetpoint<N>& node, double tau) {
  return node.q + tau * node.qd + 0.5 * tau * tau * node.qdd;
}

template <int M, class Model>
SetpointTable<Model::kDof> ik_table(const Model& m, const PosePath& path, const ChainClikSettings& s,
                                    const Vector<double, Model::kDof>& q0, double duration, double step) {
  constexpr int N = Model::kDof;
  SetpointTable<N> table;
  table.step = step;
  table.steps = step_count(duration, step, "chain ik setpoints");
  table.nodes.reserve(static_cast<std::size_t>(table.steps) + 1);
  table.task_poses.reserve(static_cast<std::size_t>(table.steps) + 1);
  for (int k = 0; k <= table.steps; ++k) {
    const Vector<double, N> start = k == 0 ? q0 : predicted<N>(table.nodes.back(), step);
    table.nodes.push_back(ik_setpoint_at<M>(m, path, s, k * step, start));
    const PoseSample d = path.evaluate(k * step);
    table.task_poses.push_back(FramePose<double>{d.R, d.p});
  }
  for_each_substep(path.breakpoints(), table.steps, step, [&](int k, double t, double h) {
    SetpointSubstep<N> sub{t, h, k, {}};
    const JointSetpoint<N>& node = table.nodes[static_cast<std::size_t>(k)];
    for (int st = 0; st < 4; ++st) {
      const double ts = rk4_stage_time(t, h, st);
      sub.stage[static_cast<std::size_t>(st)] = ik_setpoint_at<M>(m, path, s, ts, predicted<N>(node, ts - k * step));
    }
    table.substeps.push_back(sub);
  });
  return table;
}

}  // namespace chain_clik_detail

//! Setpoints from the numerical IK of the pose path (the `ik` setpoint source of a robot
//! file), on the nodes and RK4 stages of chain_clik_setpoint_table. At each time t, q_d(t) is
//! the IK of the path's pose (the rows of s.task) started from the previous node's setpoint
//! carried forward by its rates (one branch along the path), q̇_d = J†v_d and
//! q̈_d = J†(a_d − J̇q̇_d), J† the CLIK's (the pseudo-inverse, damped below
//! s.singularity_threshold). With as many joints as task rows these are the exact derivatives
//! of q_d(t). On a redundant arm q̇_d is the minimum-norm rate, q̈_d adds its null-space part
//! (I − J†J) J̇ᵀ(JJᵀ)⁻¹v_d, and the IK's minimum-norm correction of the carried-forward start
//! keeps the positions on that flow to third order per step. A NumericalFailure naming the
//! time when the IK finds no solution.
template <class Model>
SetpointTable<Model::kDof> chain_ik_setpoint_table(const Model& m, const PosePath& path, const ChainClikSettings& s,
                                                   const Vector<double, Model::kDof>& q0, double duration,
                                                   double step) {
  constexpr int N = Model::kDof;
  static_assert(N != Eigen::Dynamic, "the ik setpoints are fixed-size");
  const int rows = task_rows(s.task);
  if (rows > N)
    throw Error(std::string("the ik setpoints: the ") + task_kind_name(s.task) + " task has " + std::to_string(rows) +
                " rows and the chain " + std::to_string(N) + " joints");
  if constexpr (N >= 6)
    if (rows == 6) return chain_clik_detail::ik_table<6>(m, path, s, q0, duration, step);
  if constexpr (N >= 4)
    if (rows == 4) return chain_clik_detail::ik_table<4>(m, path, s, q0, duration, step);
  if constexpr (N >= 3) return chain_clik_detail::ik_table<3>(m, path, s, q0, duration, step);
  throw Error("the ik setpoints: no task fits a chain of " + std::to_string(N) + " joints");
}

}  // namespace robotune
