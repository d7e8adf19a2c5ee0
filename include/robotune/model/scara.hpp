#pragma once
//! The 4-DOF SCARA of the seed problem (spec §1–4): kinematics, Jacobians, dynamics and
//! the regressor, templated on Scalar (double or ceres::Jet), fixed size, no allocation.
//!
//! Joint vector q = [θ1, θ2, d3, θ4] (R, R, P, R); operational vector x = [px, py, pz, φ].
//! Joint 3 moves the end effector down: pz = d0 − d3.
//!
//! The dynamics are written in the 13 base parameters π (spec §4), in which the model is
//! linear, τ = Y(q, q̇, q̈) π:
//!
//!   π1  = b11 constant part  = Il1 + Il2 + Il4 + Im1 kr1² + Im2 + Im3 + Im4 + ml1 l1²
//!                              + ml2 (a1² + l2²) + m34 (a1² + a2²)
//!   π2  = h0                 = a1 (ml2 l2 + m34 a2)          (b11 = π1 + 2 π2 c2)
//!   π3  = b12 constant part  = Il2 + Il4 + Im2 kr2 + Im3 + Im4 + ml2 l2² + m34 a2²
//!   π4  = b22                = Il2 + Il4 + Im2 kr2² + Im3 + Im4 + ml2 l2² + m34 a2²
//!   π5  = b33                = m34 + kr3² Im3
//!   π6  = m34                = ml3 + ml4 (+ payload)         (g3 = −π6 g0)
//!   π7  = kr3 Im3                                            (b13 = b23 = −π7)
//!   π8  = Il4 + kr4 Im4                                      (b14 = b24 = π8)
//!   π9  = b44                = Il4 + kr4² Im4
//!   π10..π13 = F11..F44      = kr_i² Fm_i
//!
//! so that B, C, F and g, and with them a controller's B̂ and n̂, are built from π alone:
//! a model identified from data needs no physical parameters.

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robotune/error.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/types.hpp"

namespace robotune {

namespace detail {
//! sin and cos of one angle. For double, GCC and Clang fuse the two calls into one
//! sincos at -O1 and above where the C library has it; ceres::Jet gets two calls.
template <typename T>
void sin_cos(const T& x, T* s, T* c) {
  using std::cos;
  using std::sin;
  *s = sin(x);
  *c = cos(x);
}
}  // namespace detail

//! Physical parameters of the SCARA (spec §2), SI units.
struct ScaraParameters {
  double d0 = 1.0;    //!< height of the arm plane above the base origin [m]
  double a1 = 0.5;    //!< length of link 1 [m]
  double a2 = 0.5;    //!< length of link 2 [m]
  double l1 = 0.25;   //!< distance of link 1's centre of mass from joint 1 [m]
  double l2 = 0.25;   //!< distance of link 2's centre of mass from joint 2 [m]
  double ml1 = 25.0;  //!< mass of link 1 [kg]
  double ml2 = 25.0;  //!< mass of link 2 [kg]
  double ml3 = 10.0;  //!< mass of link 3, the vertical quill [kg]
  double ml4 = 0.0;   //!< mass of link 4 without payload [kg]
  double Il1 = 5.0;   //!< inertia of link 1 about the vertical through its CoM [kg m²]
  double Il2 = 5.0;   //!< inertia of link 2 about the vertical through its CoM [kg m²]
  double Il4 = 1.0;   //!< inertia of link 4 about its axis [kg m²]
  std::array<double, 4> kr{1.0, 1.0, 50.0, 20.0};       //!< gear ratios [-, -, rad/m, -]
  std::array<double, 4> Im{1e-4, 1e-4, 0.01, 0.005};    //!< rotor inertias [kg m²]
  std::array<double, 4> Fm{1e-4, 1e-4, 0.01, 0.005};    //!< rotor viscous friction [N m s/rad]
  double g0 = 9.81;   //!< gravity along −z [m/s²]
};

template <typename Scalar>
class ScaraModel {
 public:
  static constexpr int kDof = 4;
  static constexpr int kTaskDim = 4;
  static constexpr int kNumBaseParameters = 13;
  static constexpr const char* kTypeName = "scara";
  using ScalarType = Scalar;

  using JointVector = Vector<Scalar, kDof>;
  using TaskVector = Vector<Scalar, kTaskDim>;
  using JointMatrix = Matrix<Scalar, kDof, kDof>;
  using Jacobian = Matrix<Scalar, kTaskDim, kDof>;
  using BaseParameters = Vector<Scalar, kNumBaseParameters>;
  using Regressor = Matrix<Scalar, kDof, kNumBaseParameters>;

  //! Names of the base parameters, in the order of π (see the header comment).
  static constexpr std::array<const char*, kNumBaseParameters> kBaseParameterNames{
      "b11_const", "h0", "b12_const", "b22", "b33", "m34", "kr3_Im3",
      "Il4_kr4_Im4", "b44", "F11", "F22", "F33", "F44"};

  ScaraModel() = default;

  //! A model from its kinematic constants d0, a1, a2, gravity and base parameters π.
  ScaraModel(const Scalar& d0, const Scalar& a1, const Scalar& a2, const Scalar& g0,
             const BaseParameters& pi, const JointLimits<kDof>& limits)
      : d0_(d0), a1_(a1), a2_(a2), g0_(g0), pi_(pi), limits_(limits) {
    // Constants of the structured solve in forward_dynamics (b33 = π5, b44 = π9 > 0 for
    // any physical robot; a zero leaves them infinite and the solve non-finite).
    inv_b33_ = Scalar(1) / pi_(4);
    inv_b44_ = Scalar(1) / pi_(8);
    kappa_ = pi_(6) * pi_(6) * inv_b33_ + pi_(7) * pi_(7) * inv_b44_;
  }

  //! The model of a robot with physical parameters p carrying a point payload [kg]
  //! on the joint-4 axis (it adds to ml4).
  static ScaraModel from_physical(const ScaraParameters& p, double payload,
                                  const JointLimits<kDof>& limits) {
    ScaraModel m(Scalar(p.d0), Scalar(p.a1), Scalar(p.a2), Scalar(p.g0),
                 base_parameters(p, payload).template cast<Scalar>(), limits);
    m.physical_ = p;
    m.payload_ = payload;
    return m;
  }

  //! The base parameters π of physical parameters p with a payload [kg].
  static Vector<double, kNumBaseParameters> base_parameters(const ScaraParameters& p,
                                                            double payload) {
    const double m34 = p.ml3 + p.ml4 + payload;
    const auto& kr = p.kr;
    const auto& Im = p.Im;
    Vector<double, kNumBaseParameters> pi;
    pi(0) = p.Il1 + p.Il2 + p.Il4 + Im[0] * kr[0] * kr[0] + Im[1] + Im[2] + Im[3] +
            p.ml1 * p.l1 * p.l1 + p.ml2 * (p.a1 * p.a1 + p.l2 * p.l2) +
            m34 * (p.a1 * p.a1 + p.a2 * p.a2);
    pi(1) = p.a1 * (p.ml2 * p.l2 + m34 * p.a2);
    pi(2) = p.Il2 + p.Il4 + Im[1] * kr[1] + Im[2] + Im[3] + p.ml2 * p.l2 * p.l2 +
            m34 * p.a2 * p.a2;
    pi(3) = p.Il2 + p.Il4 + Im[1] * kr[1] * kr[1] + Im[2] + Im[3] + p.ml2 * p.l2 * p.l2 +
            m34 * p.a2 * p.a2;
    pi(4) = m34 + kr[2] * kr[2] * Im[2];
    pi(5) = m34;
    pi(6) = kr[2] * Im[2];
    pi(7) = p.Il4 + kr[3] * Im[3];
    pi(8) = p.Il4 + kr[3] * kr[3] * Im[3];
    for (int i = 0; i < 4; ++i) pi(9 + i) = kr[i] * kr[i] * p.Fm[i];
    return pi;
  }

  template <typename T>
  ScaraModel<T> cast() const {
    ScaraModel<T> m(T(d0_), T(a1_), T(a2_), T(g0_), pi_.template cast<T>(), limits_);
    m.physical_ = physical_;
    m.payload_ = payload_;
    return m;
  }

  int dof() const { return kDof; }

  //! A copy carrying a payload rigidly attached to the tool (joint-4) frame: mass [kg],
  //! centre of mass in the tool frame (on the joint-4 axis: x = y = 0, else the SCARA's
  //! structure, and these 13 parameters, no longer hold) and inertia about it [kg m²], of
  //! which only the vertical moment Izz acts on a SCARA. With m34 → m34 + m, Il4 → Il4 + Izz
  //! in the header's π: π1 += m (a1² + a2²) + Izz, π2 += m a1 a2, π3, π4 += m a2² + Izz,
  //! π5, π6 += m, π8, π9 += Izz.
  ScaraModel with_payload(double mass, const Eigen::Vector3d& com_tool,
                          const Eigen::Matrix3d& inertia_com_tool = Eigen::Matrix3d::Zero()) const {
    if (!(mass >= 0.0)) throw Error("payload mass " + std::to_string(mass) + " kg must be >= 0");
    if (com_tool.head<2>().norm() > 1e-12) {
      throw Error("a SCARA payload must sit on the joint-4 axis (com x = y = 0 in the tool frame)");
    }
    const Scalar m(mass), izz(inertia_com_tool(2, 2));
    BaseParameters pi = pi_;
    pi(0) += m * (a1_ * a1_ + a2_ * a2_) + izz;
    pi(1) += m * a1_ * a2_;
    pi(2) += m * a2_ * a2_ + izz;
    pi(3) += m * a2_ * a2_ + izz;
    pi(4) += m;
    pi(5) += m;
    pi(7) += izz;
    pi(8) += izz;
    ScaraModel out(d0_, a1_, a2_, g0_, pi, limits_);
    // A payload inertia is not a scaled link: the copy forgets the physical parameters.
    if (inertia_com_tool(2, 2) == 0.0) out.physical_ = physical_;
    out.payload_ = payload_ + mass;
    return out;
  }

  //! A copy whose link masses and inertias are scaled by s (motors unchanged, the
  //! payload kept), as the problem file's `mass_scale`. Needs the physical parameters: a
  //! model made from base parameters alone (an identified one) throws.
  ScaraModel with_scaled_masses(double s) const {
    if (!physical_) throw Error("this SCARA model has no physical link parameters to scale (identified model)");
    if (!(s >= 0.0)) throw Error("mass scale " + std::to_string(s) + " must be >= 0");
    ScaraParameters p = *physical_;
    p.ml1 *= s;
    p.ml2 *= s;
    p.ml3 *= s;
    p.ml4 *= s;
    p.Il1 *= s;
    p.Il2 *= s;
    p.Il4 *= s;
    return from_physical(p, payload_, limits_);
  }

  const BaseParameters& parameters() const { return pi_; }
  const JointLimits<kDof>& joint_limits() const { return limits_; }
  const Scalar& d0() const { return d0_; }
  const Scalar& a1() const { return a1_; }
  const Scalar& a2() const { return a2_; }
  const Scalar& gravity() const { return g0_; }

  // ---------------------------------------------------------------- kinematics (§3)

  //! Direct kinematics k(q) = [a1 c1 + a2 c12, a1 s1 + a2 s12, d0 − d3, θ1 + θ2 + θ4].
  template <typename T>
  Vector<T, kTaskDim> forward_kinematics(const Vector<T, kDof>& q) const {
    using std::cos;
    using std::sin;
    const T q12 = q(0) + q(1);
    Vector<T, kTaskDim> x;
    x << a1_ * cos(q(0)) + a2_ * cos(q12), a1_ * sin(q(0)) + a2_ * sin(q12), d0_ - q(2),
        q12 + q(3);
    return x;
  }

  //! Analytic Jacobian J_A(q) = ∂k/∂q (spec §3).
  template <typename T>
  Matrix<T, kTaskDim, kDof> analytic_jacobian(const Vector<T, kDof>& q) const {
    using std::cos;
    using std::sin;
    const T q12 = q(0) + q(1);
    const T s12 = sin(q12), c12 = cos(q12);
    Matrix<T, kTaskDim, kDof> J;
    J << -a1_ * sin(q(0)) - a2_ * s12, -a2_ * s12, T(0), T(0),
        a1_ * cos(q(0)) + a2_ * c12, a2_ * c12, T(0), T(0),
        T(0), T(0), T(-1), T(0),
        T(1), T(1), T(0), T(1);
    return J;
  }

  //! J̇_A(q, q̇) = d/dt J_A; only the first two rows are non-zero.
  template <typename T>
  Matrix<T, kTaskDim, kDof> jacobian_derivative(const Vector<T, kDof>& q,
                                                const Vector<T, kDof>& qd) const {
    using std::cos;
    using std::sin;
    const T q12 = q(0) + q(1);
    const T w12 = qd(0) + qd(1);
    const T s12 = sin(q12), c12 = cos(q12);
    const T c1 = cos(q(0)), s1 = sin(q(0));
    Matrix<T, kTaskDim, kDof> Jd = Matrix<T, kTaskDim, kDof>::Zero();
    Jd(0, 0) = -a1_ * c1 * qd(0) - a2_ * c12 * w12;
    Jd(0, 1) = -a2_ * c12 * w12;
    Jd(1, 0) = -a1_ * s1 * qd(0) - a2_ * s12 * w12;
    Jd(1, 1) = -a2_ * s12 * w12;
    return Jd;
  }

  //! det J_A = −a1 a2 sin θ2: J_A is singular where it vanishes (arm stretched or folded).
  template <typename T>
  T jacobian_determinant(const Vector<T, kDof>& q) const {
    using std::sin;
    return -a1_ * a2_ * sin(q(1));
  }

  //! Distance from the kinematic singularity, |sin θ2| ∈ [0, 1] (= |det J_A| / (a1 a2)).
  template <typename T>
  T singularity_measure(const Vector<T, kDof>& q) const {
    using std::abs;
    using std::sin;
    return abs(sin(q(1)));
  }

  //! Link frames: frame i after joint i, at joint i's origin (frame 1 at the base axis at
  //! height d0, frame 2 on the joint-2 axis, frames 3 and 4 at the end effector), each
  //! rotated by the sum of the angles before it about +z.
  template <typename T>
  void link_frames(const Vector<T, kDof>& q, FramePose<T>* frames) const {
    using std::cos;
    using std::sin;
    const T q12 = q(0) + q(1);
    const T x1 = a1_ * cos(q(0)), y1 = a1_ * sin(q(0));
    const T px = x1 + a2_ * cos(q12), py = y1 + a2_ * sin(q12);
    const T angle[4] = {q(0), q12, q12, q12 + q(3)};
    const T xs[4] = {T(0), x1, px, px}, ys[4] = {T(0), y1, py, py};
    const T zs[4] = {T(d0_), T(d0_), d0_ - q(2), d0_ - q(2)};
    for (int i = 0; i < 4; ++i) {
      const T c = cos(angle[i]), s = sin(angle[i]);
      frames[i].rotation << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
      frames[i].position << xs[i], ys[i], zs[i];
    }
  }

  //! The tool (joint-4) frame: position k(q)[0..2], rotation Rz(φ).
  template <typename T>
  FramePose<T> tool_pose(const Vector<T, kDof>& q) const {
    FramePose<T> f[4];
    link_frames(q, f);
    return f[3];
  }

  //! Geometric Jacobian, rows vx vy vz ωx ωy ωz in the base frame: J_A's rows 1–3, two
  //! zero rows, J_A's row 4 (φ̇ = ωz for a SCARA).
  template <typename T>
  Matrix<T, 6, kDof> geometric_jacobian(const Vector<T, kDof>& q) const {
    const Matrix<T, kTaskDim, kDof> JA = analytic_jacobian(q);
    Matrix<T, 6, kDof> J = Matrix<T, 6, kDof>::Zero();
    J.template topRows<3>() = JA.template topRows<3>();
    J.row(5) = JA.row(3);
    return J;
  }

  //! J̇ q̇ in the geometric Jacobian's rows (only vx, vy are non-zero).
  template <typename T>
  Vector<T, 6> jacobian_derivative_times_qd(const Vector<T, kDof>& q, const Vector<T, kDof>& qd) const {
    const Vector<T, kTaskDim> a = jacobian_derivative(q, qd) * qd;
    Vector<T, 6> out = Vector<T, 6>::Zero();
    out(0) = a(0);
    out(1) = a(1);
    return out;
  }

  // ---------------------------------------------------------------- dynamics (§4)

  //! Inertia matrix B(q) from the base parameters.
  template <typename T>
  Matrix<T, kDof, kDof> inertia_matrix(const Vector<T, kDof>& q) const {
    using std::cos;
    const T hc = pi_(1) * cos(q(1));
    Matrix<T, kDof, kDof> B;
    const T b11 = pi_(0) + T(2) * hc, b12 = pi_(2) + hc;
    const T b13 = T(-pi_(6)), b14 = T(pi_(7));
    B << b11, b12, b13, b14,
        b12, T(pi_(3)), b13, b14,
        b13, b13, T(pi_(4)), T(0),
        b14, b14, T(0), T(pi_(8));
    return B;
  }

  //! Christoffel-form C(q, q̇): with h = π2 s2, c11 = −h θ̇2, c12 = −h (θ̇1 + θ̇2),
  //! c21 = h θ̇1, all other entries 0, so that Ḃ − 2C is skew-symmetric.
  template <typename T>
  Matrix<T, kDof, kDof> coriolis_matrix(const Vector<T, kDof>& q,
                                        const Vector<T, kDof>& qd) const {
    using std::sin;
    const T h = pi_(1) * sin(q(1));
    Matrix<T, kDof, kDof> C = Matrix<T, kDof, kDof>::Zero();
    C(0, 0) = -h * qd(1);
    C(0, 1) = -h * (qd(0) + qd(1));
    C(1, 0) = h * qd(0);
    return C;
  }

  //! Gravity torque g(q) = [0, 0, −m34 g0, 0].
  template <typename T>
  Vector<T, kDof> gravity_torque(const Vector<T, kDof>& /*q*/) const {
    Vector<T, kDof> g = Vector<T, kDof>::Zero();
    g(2) = T(-pi_(5) * g0_);
    return g;
  }

  //! Viscous friction matrix F = diag(kr_i² Fm_i).
  JointMatrix friction_matrix() const {
    return pi_.template tail<4>().asDiagonal();
  }

  //! n(q, q̇) = C(q, q̇) q̇ + F q̇ + g(q), written out without forming C.
  template <typename T>
  Vector<T, kDof> nonlinear_terms(const Vector<T, kDof>& q, const Vector<T, kDof>& qd) const {
    using std::sin;
    return nonlinear_terms_sc(T(sin(q(1))), qd);
  }

  //! n from s2 = sin θ2.
  template <typename T>
  Vector<T, kDof> nonlinear_terms_sc(const T& s2, const Vector<T, kDof>& qd) const {
    const T h = pi_(1) * s2;
    Vector<T, kDof> n;
    n(0) = -h * (T(2) * qd(0) * qd(1) + qd(1) * qd(1)) + pi_(9) * qd(0);
    n(1) = h * qd(0) * qd(0) + pi_(10) * qd(1);
    n(2) = -pi_(5) * g0_ + pi_(11) * qd(2);
    n(3) = pi_(12) * qd(3);
    return n;
  }

  //! Inverse dynamics τ = B(q) q̈ + n(q, q̇), written out (one sin/cos pair, no B formed):
  //!   τ1 = (π1 + 2 π2 c2) q̈1 + (π3 + π2 c2) q̈2 − π7 q̈3 + π8 q̈4 + n1,
  //!   τ2 = (π3 + π2 c2) q̈1 + π4 q̈2 − π7 q̈3 + π8 q̈4 + n2,
  //!   τ3 = −π7 (q̈1 + q̈2) + π5 q̈3 + n3,   τ4 = π8 (q̈1 + q̈2) + π9 q̈4 + n4.
  template <typename T>
  Vector<T, kDof> inverse_dynamics(const Vector<T, kDof>& q, const Vector<T, kDof>& qd,
                                   const Vector<T, kDof>& qdd) const {
    T s2, c2;
    detail::sin_cos(q(1), &s2, &c2);
    const T hc = pi_(1) * c2;
    const T a12 = qdd(0) + qdd(1);
    const T common = pi_(7) * qdd(3) - pi_(6) * qdd(2);
    Vector<T, kDof> tau = nonlinear_terms_sc(s2, qd);
    tau(0) += (pi_(0) + T(2) * hc) * qdd(0) + (pi_(2) + hc) * qdd(1) + common;
    tau(1) += (pi_(2) + hc) * qdd(0) + pi_(3) * qdd(1) + common;
    tau(2) += -pi_(6) * a12 + pi_(4) * qdd(2);
    tau(3) += pi_(7) * a12 + pi_(8) * qdd(3);
    return tau;
  }

  //! Forward dynamics q̈ = B(q)⁻¹ (τ − n(q, q̇)) by a structured solve: rows 3 and 4 give
  //! q̈3 = (r3 + π7 σ)/π5 and q̈4 = (r4 − π8 σ)/π9 with σ = q̈1 + q̈2; substituted into rows
  //! 1 and 2 they leave the 2×2 system (B_12 − κ 1 1ᵀ) [q̈1; q̈2] = [r1; r2] + δ, with
  //! κ = π7²/π5 + π8²/π9 and δ = π7 r3/π5 − π8 r4/π9, solved in closed form.
  template <typename T>
  Vector<T, kDof> forward_dynamics(const Vector<T, kDof>& q, const Vector<T, kDof>& qd,
                                   const Vector<T, kDof>& tau) const {
    T s2, c2;
    detail::sin_cos(q(1), &s2, &c2);
    const Vector<T, kDof> r = tau - nonlinear_terms_sc(s2, qd);
    const T hc = pi_(1) * c2;
    const T m11 = pi_(0) + T(2) * hc - kappa_, m12 = pi_(2) + hc - kappa_;
    const T m22 = T(pi_(3) - kappa_);
    const T delta = pi_(6) * inv_b33_ * r(2) - pi_(7) * inv_b44_ * r(3);
    const T r1 = r(0) + delta, r2 = r(1) + delta;
    const T inv_det = T(1) / (m11 * m22 - m12 * m12);
    Vector<T, kDof> qdd;
    qdd(0) = (m22 * r1 - m12 * r2) * inv_det;
    qdd(1) = (m11 * r2 - m12 * r1) * inv_det;
    const T sigma = qdd(0) + qdd(1);
    qdd(2) = (r(2) + pi_(6) * sigma) * inv_b33_;
    qdd(3) = (r(3) - pi_(7) * sigma) * inv_b44_;
    return qdd;
  }

  //! Kinetic energy T = ½ q̇ᵀ B(q) q̇ [J].
  template <typename T>
  T kinetic_energy(const Vector<T, kDof>& q, const Vector<T, kDof>& qd) const {
    return T(0.5) * qd.dot(inertia_matrix(q) * qd);
  }

  //! Potential energy U = m34 g0 (d0 − d3) [J] (links 1 and 2 move in a horizontal plane).
  template <typename T>
  T potential_energy(const Vector<T, kDof>& q) const {
    return pi_(5) * g0_ * (d0_ - q(2));
  }

  //! Regressor Y(q, q̇, q̈) with τ = Y π (columns in the order of π).
  template <typename T>
  Matrix<T, kDof, kNumBaseParameters> regressor(const Vector<T, kDof>& q,
                                                const Vector<T, kDof>& qd,
                                                const Vector<T, kDof>& qdd) const {
    using std::cos;
    using std::sin;
    const T c2 = cos(q(1)), s2 = sin(q(1));
    Matrix<T, kDof, kNumBaseParameters> Y = Matrix<T, kDof, kNumBaseParameters>::Zero();
    Y(0, 0) = qdd(0);
    Y(0, 1) = c2 * (T(2) * qdd(0) + qdd(1)) - s2 * (T(2) * qd(0) * qd(1) + qd(1) * qd(1));
    Y(0, 2) = qdd(1);
    Y(0, 6) = -qdd(2);
    Y(0, 7) = qdd(3);
    Y(0, 9) = qd(0);
    Y(1, 1) = c2 * qdd(0) + s2 * qd(0) * qd(0);
    Y(1, 2) = qdd(0);
    Y(1, 3) = qdd(1);
    Y(1, 6) = -qdd(2);
    Y(1, 7) = qdd(3);
    Y(1, 10) = qd(1);
    Y(2, 4) = qdd(2);
    Y(2, 5) = T(-g0_);
    Y(2, 6) = -(qdd(0) + qdd(1));
    Y(2, 11) = qd(2);
    Y(3, 7) = qdd(0) + qdd(1);
    Y(3, 8) = qdd(3);
    Y(3, 12) = qd(3);
    return Y;
  }

 private:
  template <typename T>
  friend class ScaraModel;
  std::optional<ScaraParameters> physical_;  //!< when built from physical parameters
  double payload_ = 0.0;                     //!< [kg], with physical_
  Scalar d0_{1.0}, a1_{0.5}, a2_{0.5}, g0_{9.81};
  BaseParameters pi_ = BaseParameters::Zero();
  Scalar inv_b33_{0}, inv_b44_{0}, kappa_{0};
  JointLimits<kDof> limits_;
};

}  // namespace robotune
