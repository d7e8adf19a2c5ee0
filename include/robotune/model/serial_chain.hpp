#pragma once
//! `SerialChain<Scalar, N>`: the rigid-body dynamics of any serial manipulator with N moving
//! joints (revolute, continuous or prismatic, about any axis), its motors and friction,
//! built from a `ChainDescription` (the plain data a URDF or DH loader produces).
//!
//! N is a compile-time size (1…7 in practice: Eigen fixed-size storage on the stack, no heap
//! inside a call) or Eigen::Dynamic (any number of joints, heap-allocated temporaries).
//! Every algorithm is a member template on the state's scalar T (double or ceres::Jet), as
//! in `ScaraModel`, so that a double model can be evaluated on Jet states.
//!
//! ## Conventions
//!
//! Spatial vectors follow Featherstone (Rigid Body Dynamics Algorithms, 2008), expressed in
//! the base frame at its origin O ("world coordinates", §2.8 there): a motion vector is
//! [ω; v_O] (v_O the velocity of the body point at O), a force vector [n_O; f]. The motion
//! axis of joint i is S_i = [z_i; p_i × z_i] (revolute) or [0; z_i] (prismatic), z_i the
//! joint axis and p_i frame i's origin in the base frame. In these coordinates the spatial
//! inertia of a body is the triple (m, h = m c, I_O) with I_O its rotational inertia about
//! O, composite inertias are plain sums, and
//!   I v = [I_O ω + h × v; m v − h × ω],   v ×* f = [ω × n + v × f; ω × f].
//!
//! ## Motors (spec `scara-seed.md` §1, §4)
//!
//! Motor i sits on link i−1 (motor 0 on the fixed base); its rotor turns about joint i's
//! axis with angle k_r,i q_i relative to that link, so its angular velocity is
//! ω_m,i = ω_{i−1} + k_r,i q̇_i z_i. The rotor is axisymmetric: its mass and transverse
//! inertia belong to link i−1 (its mass is merged into link i−1 at joint i's origin), and
//! its axial inertia I_m,i enters the kinetic energy as ½ I_m,i (z_iᵀ ω_{i−1} + k_r,i q̇_i)².
//! This is the model of Siciliano et al., Robotics (2009) §7.2 and §7.5 (the coupling terms
//! b_{j,i} = k_r,i I_m,i z_iᵀ ω-axis_j). `armature_only` keeps only k_r² I_m on B's diagonal.
//!
//! ## Friction
//!
//! τ_f,i = F_v,i q̇_i + F_c,i tanh(q̇_i / w_i), the sign smoothed over the joint's width w_i
//! (FrictionDescription::coulomb_width, by default kCoulombWidth = 1e-3 rad/s or m/s) so
//! that gradients exist; the friction is seen at the joint (for the SCARA, F_v = k_r² F_m).
//! w_i is a fixed property of the joint, as its gear ratio: not a parameter of π.

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robotune/error.hpp"
#include "robotune/model/chain_description.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/model/rigid_body_inertia.hpp"
#include "robotune/types.hpp"

namespace robotune {

namespace chain_detail {

//! std::array for a fixed N, std::vector for Eigen::Dynamic.
template <typename X, int N>
struct Slots {
  using type = std::array<X, N>;
  static type make(int /*n*/) { return type{}; }
};
template <typename X>
struct Slots<X, Eigen::Dynamic> {
  using type = std::vector<X>;
  static type make(int n) { return type(static_cast<std::size_t>(n)); }
};

template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using M3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using V6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using M6 = Eigen::Matrix<T, 6, 6>;

//! Spatial inertia in world coordinates, (m, h = m c, I_O).
template <typename T>
struct SpatialInertia {
  T m;
  V3<T> h;
  M3<T> I;
  void set_zero() {
    m = T(0);
    h.setZero();
    I.setZero();
  }
  //! I v = [I_O ω + h × v; m v − h × ω].
  V6<T> operator*(const V6<T>& v) const {
    V6<T> f;
    const V3<T> w = v.template head<3>(), lin = v.template tail<3>();
    f.template head<3>() = I * w + h.cross(lin);
    f.template tail<3>() = m * lin - h.cross(w);
    return f;
  }
  //! The 6×6 matrix [[I_O, [h]×], [[h]×ᵀ, m 1]] of `operator*`.
  M6<T> matrix() const {
    M6<T> M;
    M.template topLeftCorner<3, 3>() = I;
    M3<T> H;
    H << T(0), -h(2), h(1), h(2), T(0), -h(0), -h(1), h(0), T(0);
    M.template topRightCorner<3, 3>() = H;
    M.template bottomLeftCorner<3, 3>() = H.transpose();
    M.template bottomRightCorner<3, 3>() = m * M3<T>::Identity();
    return M;
  }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
};

//! v × x for motion vectors (crm).
template <typename T>
V6<T> cross_motion(const V6<T>& v, const V6<T>& x) {
  V6<T> r;
  const V3<T> w = v.template head<3>(), u = v.template tail<3>();
  r.template head<3>() = w.cross(V3<T>(x.template head<3>()));
  r.template tail<3>() = w.cross(V3<T>(x.template tail<3>())) + u.cross(V3<T>(x.template head<3>()));
  return r;
}

//! v ×* f for force vectors (crf).
template <typename T>
V6<T> cross_force(const V6<T>& v, const V6<T>& f) {
  V6<T> r;
  const V3<T> w = v.template head<3>(), u = v.template tail<3>();
  r.template head<3>() = w.cross(V3<T>(f.template head<3>())) + u.cross(V3<T>(f.template tail<3>()));
  r.template tail<3>() = w.cross(V3<T>(f.template tail<3>()));
  return r;
}

//! Rotation by angle θ about the unit axis a: R = 1 + s [a]× + (1 − c) [a]×² (Rodrigues).
template <typename T, typename A>
M3<T> axis_rotation(const A& a, const T& theta) {
  using std::cos;
  using std::sin;
  const T s = sin(theta), c = cos(theta), t = T(1) - c;
  const T x = T(a(0)), y = T(a(1)), z = T(a(2));
  M3<T> R;
  R << c + x * x * t, x * y * t - z * s, x * z * t + y * s,
       y * x * t + z * s, c + y * y * t, y * z * t - x * s,
       z * x * t - y * s, z * y * t + x * s, c + z * z * t;
  return R;
}

}  // namespace chain_detail

template <typename Scalar, int N = Eigen::Dynamic>
class SerialChain {
 public:
  static constexpr int kDof = N;
  //! Standard parameters per link: m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz
  //! (inertia about the link frame origin, link-frame axes).
  static constexpr int kLinkParameters = 10;
  //! 10 link parameters per link, then (after all links) N rotor inertias I_m, N viscous
  //! F_v, N Coulomb F_c+ and N Coulomb F_c− coefficients: 14 N in all.
  static constexpr int kParametersPerJoint = 14;
  static constexpr int kNumParameters = N == Eigen::Dynamic ? Eigen::Dynamic : kParametersPerJoint * N;
  static constexpr const char* kTypeName = "serial_chain";
  using ScalarType = Scalar;

  using JointVector = Vector<Scalar, N>;
  using JointMatrix = Matrix<Scalar, N, N>;
  using GeometricJacobian = Matrix<Scalar, 6, N>;
  using Parameters = Vector<Scalar, kNumParameters>;
  template <typename T>
  using TV = Vector<T, N>;
  template <typename T>
  using TM = Matrix<T, N, N>;

  //! One moving joint, the link it carries and its motor, with parameters in Scalar.
  struct Joint {
    JointType type = JointType::kRevolute;
    Eigen::Matrix<Scalar, 3, 3> origin_rotation;  //!< frame i−1 → frame i at q = 0
    Eigen::Matrix<Scalar, 3, 1> origin_xyz;       //!< [m], in frame i−1
    Eigen::Matrix<Scalar, 3, 1> axis;             //!< unit, in frame i
    // Link inertial in frame i (the next motor's rotor mass merged in).
    Scalar mass{0};                               //!< [kg]
    Eigen::Matrix<Scalar, 3, 1> first_moment;     //!< h = m c [kg m]
    Eigen::Matrix<Scalar, 3, 3> inertia_origin;   //!< I_O about frame i's origin [kg m²]
    Scalar gear_ratio{1}, rotor_inertia{0};
    bool armature_only = true;
    Scalar viscous{0};
    Scalar coulomb{0}, coulomb_negative{0};  //!< magnitudes for q̇ > 0 and q̇ < 0
    double coulomb_width = kCoulombWidth;    //!< w of tanh(q̇/w) [rad/s or m/s], > 0
  };

  SerialChain() = default;

  //! Builds the chain; throws robotune::Error naming `d.source` and the joint when the
  //! description cannot be a chain of N joints (wrong count, zero axis, bad inertia…).
  explicit SerialChain(const ChainDescription& d) : limits_(static_cast<int>(d.joints.size())) {
    const int n = static_cast<int>(d.joints.size());
    if (N != Eigen::Dynamic && n != N) {
      throw Error(d.source + ": the chain has " + std::to_string(n) + " moving joints, this model takes " +
                  std::to_string(N));
    }
    if (n == 0) throw Error(d.source + ": the chain has no moving joint");
    n_ = n;
    joints_ = chain_detail::Slots<Joint, N>::make(n);
    for (int i = 0; i < n; ++i) {
      const JointDescription& jd = d.joints[static_cast<std::size_t>(i)];
      const std::string where = d.source + ": joint '" + jd.name + "'";
      if (!jd.axis.allFinite() || jd.axis.norm() < 1e-12) throw Error(where + ": the joint axis is zero");
      if (!jd.origin_xyz.allFinite() || !jd.origin_rotation.coeffs().allFinite()) {
        throw Error(where + ": the joint origin is not finite");
      }
      RigidBodyInertia link = jd.link;
      const std::string bad = inertia_error(link);
      if (!bad.empty()) throw Error(where + ", link '" + jd.child_link + "': " + bad);
      // The rotor of the next motor rides on this link, at the next joint's origin.
      if (i + 1 < n) {
        const JointDescription& next = d.joints[static_cast<std::size_t>(i + 1)];
        if (next.motor.rotor_mass < 0.0) throw Error(d.source + ": joint '" + next.name + "': negative rotor mass");
        if (next.motor.rotor_mass > 0.0) {
          RigidBodyInertia rotor;
          rotor.mass = next.motor.rotor_mass;
          link = merge_inertia(link, rotor, Eigen::Isometry3d(Eigen::Translation3d(next.origin_xyz)));
        }
      }
      if (jd.motor.rotor_inertia < 0.0) throw Error(where + ": negative rotor inertia");
      if (!std::isfinite(jd.motor.gear_ratio)) throw Error(where + ": gear ratio is not finite");
      const double c_neg = std::isnan(jd.friction.coulomb_negative) ? jd.friction.coulomb : jd.friction.coulomb_negative;
      if (!(jd.friction.viscous >= 0.0) || !(jd.friction.coulomb >= 0.0) || !(c_neg >= 0.0)) {
        throw Error(where + ": friction coefficients must be finite and >= 0");
      }
      if (!(jd.friction.coulomb_width > 0.0) || !std::isfinite(jd.friction.coulomb_width)) {
        throw Error(where + ": coulomb_width = " + std::to_string(jd.friction.coulomb_width) +
                    " (limit: finite and > 0 rad/s or m/s)");
      }
      Joint& j = joints_[static_cast<std::size_t>(i)];
      j.type = jd.type;
      j.origin_rotation = jd.origin_rotation.normalized().toRotationMatrix().template cast<Scalar>();
      j.origin_xyz = jd.origin_xyz.template cast<Scalar>();
      j.axis = jd.axis.normalized().template cast<Scalar>();
      j.mass = Scalar(link.mass);
      j.first_moment = (link.mass * link.com).template cast<Scalar>();
      j.inertia_origin = inertia_about_origin(link).template cast<Scalar>();
      j.gear_ratio = Scalar(jd.motor.gear_ratio);
      j.rotor_inertia = Scalar(jd.motor.rotor_inertia);
      j.armature_only = jd.motor.armature_only;
      j.viscous = Scalar(jd.friction.viscous);
      j.coulomb = Scalar(jd.friction.coulomb);
      j.coulomb_negative = Scalar(c_neg);
      j.coulomb_width = jd.friction.coulomb_width;
      const bool bounded = jd.type != JointType::kContinuous;
      limits_.lower[i] = bounded ? jd.lower : -JointLimits<N>::kInf;
      limits_.upper[i] = bounded ? jd.upper : JointLimits<N>::kInf;
      limits_.velocity[i] = jd.velocity_limit;
      limits_.effort[i] = jd.effort_limit;
      names_.push_back(jd.name);
    }
    tool_rotation_ = d.tool.linear().template cast<Scalar>();
    tool_position_ = d.tool.translation().template cast<Scalar>();
    gravity_ = d.gravity.template cast<Scalar>();
    source_ = d.source;
  }

  //! The same chain with another scalar type (e.g. ceres::Jet for derivatives with
  //! respect to the parameters).
  template <typename NewScalar>
  SerialChain<NewScalar, N> cast() const {
    SerialChain<NewScalar, N> out;
    out.n_ = n_;
    out.joints_ = chain_detail::Slots<typename SerialChain<NewScalar, N>::Joint, N>::make(n_);
    for (int i = 0; i < n_; ++i) {
      const Joint& a = joint(i);
      auto& b = out.joints_[static_cast<std::size_t>(i)];
      b.type = a.type;
      b.origin_rotation = a.origin_rotation.template cast<NewScalar>();
      b.origin_xyz = a.origin_xyz.template cast<NewScalar>();
      b.axis = a.axis.template cast<NewScalar>();
      b.mass = NewScalar(a.mass);
      b.first_moment = a.first_moment.template cast<NewScalar>();
      b.inertia_origin = a.inertia_origin.template cast<NewScalar>();
      b.gear_ratio = NewScalar(a.gear_ratio);
      b.rotor_inertia = NewScalar(a.rotor_inertia);
      b.armature_only = a.armature_only;
      b.viscous = NewScalar(a.viscous);
      b.coulomb = NewScalar(a.coulomb);
      b.coulomb_negative = NewScalar(a.coulomb_negative);
      b.coulomb_width = a.coulomb_width;
    }
    out.tool_rotation_ = tool_rotation_.template cast<NewScalar>();
    out.tool_position_ = tool_position_.template cast<NewScalar>();
    out.gravity_ = gravity_.template cast<NewScalar>();
    out.limits_ = limits_;
    out.names_ = names_;
    out.source_ = source_;
    return out;
  }

  int dof() const { return n_; }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  Joint& mutable_joint(int i) { return joints_[static_cast<std::size_t>(i)]; }
  const std::vector<std::string>& joint_names() const { return names_; }
  const JointLimits<N>& joint_limits() const { return limits_; }
  const Eigen::Matrix<Scalar, 3, 1>& gravity_vector() const { return gravity_; }
  const std::string& source() const { return source_; }

  //! A copy carrying a payload rigidly attached to the tool frame: mass [kg], centre of
  //! mass and inertia about it [kg m²], both in the tool frame. It merges into the last link.
  SerialChain with_payload(double mass, const Eigen::Vector3d& com_tool,
                           const Eigen::Matrix3d& inertia_com_tool = Eigen::Matrix3d::Zero()) const {
    if (!(mass >= 0.0)) throw Error("payload mass " + std::to_string(mass) + " kg must be >= 0");
    SerialChain out = *this;
    Joint& last = out.joints_[static_cast<std::size_t>(n_ - 1)];
    const Eigen::Matrix<Scalar, 3, 3> R = tool_rotation_;
    const Eigen::Matrix<Scalar, 3, 1> c = tool_position_ + R * com_tool.template cast<Scalar>();
    const Scalar m(mass);
    last.mass += m;
    last.first_moment += m * c;
    last.inertia_origin += R * inertia_com_tool.template cast<Scalar>() * R.transpose() +
                           m * (c.squaredNorm() * Eigen::Matrix<Scalar, 3, 3>::Identity() - c * c.transpose());
    return out;
  }

  //! A copy whose link masses, first moments and inertias are scaled by s (motors and
  //! friction unchanged), as the problem file's `mass_scale` scales the plant.
  SerialChain with_scaled_masses(double s) const {
    if (!(s >= 0.0)) throw Error("mass scale " + std::to_string(s) + " must be >= 0");
    SerialChain out = *this;
    for (int i = 0; i < n_; ++i) {
      Joint& j = out.joints_[static_cast<std::size_t>(i)];
      j.mass *= Scalar(s);
      j.first_moment *= Scalar(s);
      j.inertia_origin *= Scalar(s);
    }
    return out;
  }

  int num_parameters() const { return kParametersPerJoint * n_; }

  //! The full parameter vector π in the order of `regressor` (τ = Y π).
  Parameters parameters() const {
    Parameters pi(num_parameters());
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      const auto& I = j.inertia_origin;
      pi.template segment<10>(10 * i) << j.mass, j.first_moment(0), j.first_moment(1), j.first_moment(2), I(0, 0),
          I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
      pi(10 * n_ + i) = j.rotor_inertia;
      pi(11 * n_ + i) = j.viscous;
      pi(12 * n_ + i) = j.coulomb;
      pi(13 * n_ + i) = j.coulomb_negative;
    }
    return pi;
  }

  //! A copy with the parameters π (the order of `regressor`); kinematics, motor types and
  //! gear ratios unchanged. π need not be physical (an identified model).
  SerialChain with_parameters(const Parameters& pi) const {
    if (pi.size() != num_parameters()) throw Error("with_parameters: " + std::to_string(pi.size()) +
                                                   " parameters given, the chain has " + std::to_string(num_parameters()));
    SerialChain out = *this;
    for (int i = 0; i < n_; ++i) {
      Joint& j = out.joints_[static_cast<std::size_t>(i)];
      const auto p = pi.template segment<10>(10 * i);
      j.mass = p(0);
      j.first_moment << p(1), p(2), p(3);
      j.inertia_origin << p(4), p(5), p(6), p(5), p(7), p(8), p(6), p(8), p(9);
      j.rotor_inertia = pi(10 * n_ + i);
      j.viscous = pi(11 * n_ + i);
      j.coulomb = pi(12 * n_ + i);
      j.coulomb_negative = pi(13 * n_ + i);
    }
    return out;
  }

  //! Readable names of π's entries: m1, mx1, my1, mz1, Ixx1, Ixy1, Ixz1, Iyy1, Iyz1, Izz1
  //! (first moments m c, inertia about the link frame origin), Im1, Fv1, Fc+1, Fc-1, …
  std::vector<std::string> parameter_names() const {
    static const char* link[10] = {"m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
    std::vector<std::string> out(static_cast<std::size_t>(num_parameters()));
    for (int i = 0; i < n_; ++i) {
      const std::string k = std::to_string(i + 1);
      for (int c = 0; c < 10; ++c) out[static_cast<std::size_t>(10 * i + c)] = link[c] + k;
      out[static_cast<std::size_t>(10 * n_ + i)] = "Im" + k;
      out[static_cast<std::size_t>(11 * n_ + i)] = "Fv" + k;
      out[static_cast<std::size_t>(12 * n_ + i)] = "Fc+" + k;
      out[static_cast<std::size_t>(13 * n_ + i)] = "Fc-" + k;
    }
    return out;
  }

  // ------------------------------------------------------------------ kinematics

  //! Frame i's pose in the base frame for every joint i (the link frames).
  template <typename T>
  void link_frames(const TV<T>& q, FramePose<T>* frames) const {
    chain_detail::M3<T> R = chain_detail::M3<T>::Identity();
    chain_detail::V3<T> p = chain_detail::V3<T>::Zero();
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      p += R * j.origin_xyz.template cast<T>();
      R = R * j.origin_rotation.template cast<T>();
      if (j.type == JointType::kPrismatic) {
        p += R * (j.axis.template cast<T>() * q(i));
      } else {
        R = R * chain_detail::axis_rotation<T>(j.axis, q(i));
      }
      frames[i].rotation = R;
      frames[i].position = p;
    }
  }

  //! The tool frame's pose in the base frame (rotation and position).
  template <typename T>
  FramePose<T> tool_pose(const TV<T>& q) const {
    auto frames = chain_detail::Slots<FramePose<T>, N>::make(n_);
    link_frames(q, frames.data());
    const FramePose<T>& f = frames[static_cast<std::size_t>(n_ - 1)];
    FramePose<T> tool;
    tool.rotation = f.rotation * tool_rotation_.template cast<T>();
    tool.position = f.position + f.rotation * tool_position_.template cast<T>();
    return tool;
  }

  //! Geometric Jacobian of the tool frame, rows vx vy vz ωx ωy ωz in the base frame:
  //! [v_tool; ω] = J q̇, column i = [z_i × (p_tool − p_i); z_i] or [z_i; 0] (prismatic).
  template <typename T>
  Matrix<T, 6, N> geometric_jacobian(const TV<T>& q) const {
    auto frames = chain_detail::Slots<FramePose<T>, N>::make(n_);
    link_frames(q, frames.data());
    const FramePose<T>& f = frames[static_cast<std::size_t>(n_ - 1)];
    const chain_detail::V3<T> pt = f.position + f.rotation * tool_position_.template cast<T>();
    Matrix<T, 6, N> J(6, n_);
    for (int i = 0; i < n_; ++i) {
      const chain_detail::V3<T> z = frames[i].rotation * joint(i).axis.template cast<T>();
      if (joint(i).type == JointType::kPrismatic) {
        J.col(i) << z, chain_detail::V3<T>::Zero();
      } else {
        J.col(i) << z.cross(chain_detail::V3<T>(pt - frames[i].position)), z;
      }
    }
    return J;
  }

  //! J̇ q̇: the tool's linear and angular acceleration at q̈ = 0 (base frame).
  template <typename T>
  Vector<T, 6> jacobian_derivative_times_qd(const TV<T>& q, const TV<T>& qd) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    link_frames(q, frames.data());
    V6<T> v = V6<T>::Zero(), a = V6<T>::Zero();
    for (int i = 0; i < n_; ++i) {
      const V6<T> S = motion_axis(i, frames[i]);
      v += S * qd(i);
      a += cross_motion<T>(v, S) * qd(i);
    }
    const FramePose<T>& f = frames[static_cast<std::size_t>(n_ - 1)];
    const V3<T> p = f.position + f.rotation * tool_position_.template cast<T>();
    const V3<T> w = v.template head<3>(), alpha = a.template head<3>();
    const V3<T> vp = V3<T>(v.template tail<3>()) + w.cross(p);
    Vector<T, 6> out;
    out.template head<3>() = V3<T>(a.template tail<3>()) + alpha.cross(p) + w.cross(vp);
    out.template tail<3>() = alpha;
    return out;
  }

  // ------------------------------------------------------------------ dynamics

  //! Inverse dynamics τ = B(q) q̈ + C(q, q̇) q̇ + F_v q̇ + F_c tanh(q̇/w) + g(q) by the
  //! recursive Newton–Euler algorithm in world coordinates (Featherstone 2008, Table 5.1
  //! and §5.3), gravity as a base acceleration −g, rotors as extra bodies on link i−1.
  template <typename T>
  TV<T> inverse_dynamics(const TV<T>& q, const TV<T>& qd, const TV<T>& qdd) const {
    return rnea<T>(q, qd, qdd, true, true);
  }

  //! n(q, q̇) = C q̇ + F_v q̇ + F_c tanh(q̇/w) + g = τ at q̈ = 0.
  template <typename T>
  TV<T> nonlinear_terms(const TV<T>& q, const TV<T>& qd) const {
    return rnea<T>(q, qd, TV<T>::Zero(n_), true, true);
  }

  //! Gravity torque g(q).
  template <typename T>
  TV<T> gravity_torque(const TV<T>& q) const {
    const TV<T> z = TV<T>::Zero(n_);
    return rnea<T>(q, z, z, true, false);
  }

  //! Friction torque F_v q̇ + F_c+ σ+(q̇) + F_c− σ−(q̇) with t = tanh(q̇/w) (w the joint's width),
  //! σ± = ½ (t ± t²): F_c+ for q̇ ≫ w, −F_c− for q̇ ≪ −w, F_c tanh(q̇/w) when symmetric.
  template <typename T>
  TV<T> friction_torque(const TV<T>& qd) const {
    TV<T> f(n_);
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      const T t = smoothed_sign(qd(i), j.coulomb_width);
      f(i) = j.viscous * qd(i) + T(0.5) * (j.coulomb + j.coulomb_negative) * t +
             T(0.5) * (j.coulomb - j.coulomb_negative) * t * t;
    }
    return f;
  }

  //! tanh(v / width).
  template <typename T>
  static T smoothed_sign(const T& v, double width) {
    using std::tanh;
    return tanh(v / T(width));
  }

  //! Viscous friction matrix F_v = diag(F_v,i).
  JointMatrix friction_matrix() const {
    JointMatrix F = JointMatrix::Zero(n_, n_);
    for (int i = 0; i < n_; ++i) F(i, i) = joint(i).viscous;
    return F;
  }

  //! Inertia matrix B(q) by the composite rigid body algorithm in world coordinates:
  //! B_ab = S_aᵀ I^c_b S_b (a ≤ b), I^c_b the composite inertia of links b…N−1
  //! (Featherstone 2008, §6.2), plus the rotors' I_m r_iᵀ r_i with r_i,j = z_iᵀ ω-axis_j
  //! (j < i) and r_i,i = k_r,i (or k_r² I_m on the diagonal only, armature_only).
  template <typename T>
  TM<T> inertia_matrix(const TV<T>& q) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    auto S = Slots<V6<T>, N>::make(n_);
    auto Ic = Slots<SpatialInertia<T>, N>::make(n_);
    link_frames(q, frames.data());
    for (int i = 0; i < n_; ++i) {
      S[i] = motion_axis(i, frames[i]);
      Ic[i] = world_inertia<T>(i, frames[i]);
    }
    for (int i = n_ - 2; i >= 0; --i) Ic[i] += Ic[i + 1];
    TM<T> B(n_, n_);
    for (int b = 0; b < n_; ++b) {
      const V6<T> F = Ic[b] * S[b];
      for (int a = 0; a <= b; ++a) {
        B(a, b) = S[a].dot(F);
        B(b, a) = B(a, b);
      }
    }
    add_rotor_inertia<T>(frames.data(), S.data(), B);
    return B;
  }

  //! Coriolis matrix from the Christoffel symbols of the first kind,
  //!   C_ij = Σ_k Γ_ijk q̇_k,  Γ_ijk = ½ (∂B_ij/∂q_k + ∂B_ik/∂q_j − ∂B_jk/∂q_i),
  //! so that Ḃ − 2C is skew-symmetric and C is the one `ScaraModel` gives for the SCARA.
  //! ∂B/∂q_k in closed form: a body carried by joint k (all links ≥ k) turns with S_k,
  //! so ∂I/∂q_k = S_k ×* I − I S_k ×; motion axes carried by it turn as ∂S_a/∂q_k = S_k × S_a
  //! (a > k); B_ab changes only through the axes that do not move, which gives
  //!   ∂B_ab/∂q_k = −[a ≤ k] (S_k × S_a)ᵀ I^c_m S_b − [b ≤ k] S_aᵀ I^c_m (S_k × S_b),
  //! m = max(a, b, k), I^c_m including the rotors carried by links ≥ m, and the analogous
  //! terms of the rotors' own axes.
  template <typename T>
  TM<T> coriolis_matrix(const TV<T>& q, const TV<T>& qd) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    auto S = Slots<V6<T>, N>::make(n_);
    auto Ic = Slots<SpatialInertia<T>, N>::make(n_);
    link_frames(q, frames.data());
    for (int i = 0; i < n_; ++i) {
      S[i] = motion_axis(i, frames[i]);
      Ic[i] = world_inertia<T>(i, frames[i]);
      // Rotor i+1 (carried by link i): its axial inertia, I_m z zᵀ, moves with link i.
      if (i + 1 < n_ && !joint(i + 1).armature_only) {
        const V3<T> z = world_axis(i + 1, frames[i + 1]);
        Ic[i].I += T(joint(i + 1).rotor_inertia) * z * z.transpose();
      }
    }
    for (int i = n_ - 2; i >= 0; --i) Ic[i] += Ic[i + 1];
    // dB[k](a, b) = ∂B_ab/∂q_k.
    auto dB = Slots<TM<T>, N>::make(n_);
    for (int k = 0; k < n_; ++k) {
      TM<T>& D = dB[k];
      D = TM<T>::Zero(n_, n_);
      for (int b = 0; b < n_; ++b) {
        for (int a = 0; a <= b; ++a) {
          const int m = std::max(b, k);
          T val(0);
          if (a <= k) val -= cross_motion<T>(S[k], S[a]).dot(Ic[m] * S[b]);
          if (b <= k) val -= S[a].dot(Ic[m] * cross_motion<T>(S[k], S[b]));
          D(a, b) = val;
          D(b, a) = val;
        }
      }
      // Rotor i's own axis k_r z_i (carried by link i−1, so moving with every k ≤ i−1):
      // ∂B_ai/∂q_k = −[a ≤ k] k_r I_m (ω-axis_k × ω-axis_a)ᵀ z_i for a < i.
      for (int i = k + 1; i < n_; ++i) {
        const Joint& ji = joint(i);
        if (ji.armature_only) continue;
        const V3<T> z = world_axis(i, frames[i]);
        for (int a = 0; a <= k; ++a) {
          const V3<T> wk = S[k].template head<3>(), wa = S[a].template head<3>();
          const T val = -T(ji.gear_ratio * ji.rotor_inertia) * wk.cross(wa).dot(z);
          D(a, i) += val;
          D(i, a) += val;
        }
      }
    }
    TM<T> C = TM<T>::Zero(n_, n_);
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        T c(0);
        for (int k = 0; k < n_; ++k) c += (dB[k](i, j) + dB[j](i, k) - dB[i](j, k)) * qd(k);
        C(i, j) = T(0.5) * c;
      }
    }
    return C;
  }

  //! Forward dynamics q̈ = B(q)⁻¹ (τ − n(q, q̇)), the motors and friction included.
  //! It is the articulated-body algorithm (`forward_dynamics_aba`), which measured faster
  //! than the Cholesky path (`forward_dynamics_cholesky`) in robotune_bench (medians of 5,
  //! CPU time, 2026-12-15, load average 2.3 on 2 cores): UR5 (N = 6) 859 ns against
  //! 1351 ns, Panda (N = 7) 998 ns against 1528 ns (BENCHMARKS.md, "Any serial chain").
  //! Only N = 6 and 7 were timed; for N < 6 the choice is not measured.
  template <typename T>
  TV<T> forward_dynamics(const TV<T>& q, const TV<T>& qd, const TV<T>& tau) const {
    return forward_dynamics_aba<T>(q, qd, tau);
  }

  //! Forward dynamics by a Cholesky factorization of the CRBA's B: q̈ = B⁻¹ (τ − n(q, q̇)).
  template <typename T>
  TV<T> forward_dynamics_cholesky(const TV<T>& q, const TV<T>& qd, const TV<T>& tau) const {
    const TM<T> B = inertia_matrix(q);
    const TV<T> r = tau - nonlinear_terms(q, qd);
    return Eigen::LLT<TM<T>>(B).solve(r);
  }

  //! Forward dynamics by the articulated-body algorithm in world coordinates (Featherstone
  //! 2008, Table 7.1 and §7.3), gravity as a base acceleration −g. With I^A_i, p^A_i the
  //! articulated inertia and bias force of links i…N−1 and c_i = v_i × S_i q̇_i:
  //!   U_i = I^A_i S_i + k_r I_m [z_i; 0],   D_i = S_iᵀ I^A_i S_i + k_r² I_m,
  //!   u_i = τ_i − τ_f,i(q̇_i) − S_iᵀ (p^A_i + I^A_i c_i),
  //!   I^A_{i−1} += I^A_i + I^m_i − U_i U_iᵀ / D_i,
  //!   p^A_{i−1} += p^A_i + I^A_i c_i + p^m_i + U_i u_i / D_i,
  //!   q̈_i = (u_i − U_iᵀ a_{i−1}) / D_i,   a_i = a_{i−1} + S_i q̈_i + c_i.
  //! Motors: the full rotor i is a body on link i−1 with spatial inertia I^m_i = (0, 0,
  //! I_m z_i z_iᵀ) (its mass is already in link i−1) that turns with ω_m = ω_{i−1} +
  //! k_r q̇_i z_i, so joint i drives two bodies: link i through S_i and the rotor through
  //! k_r [z_i; 0]. This is exact (the rotor is a leaf of the tree): its terms in U_i, D_i
  //! and its bias p^m_i = [I_m (z_iᵀ ω_m) ω_m × z_i; 0] on link i−1 follow from joint i's
  //! equation τ_i = S_iᵀ f_i + k_r z_iᵀ n_m; its velocity-product acceleration k_r q̇_i
  //! ω_{i−1} × z_i is normal to z_i and so adds nothing. An armature-only motor adds
  //! k_r² I_m to D_i only. Friction enters as the known joint torque −τ_f(q̇).
  template <typename T>
  TV<T> forward_dynamics_aba(const TV<T>& q, const TV<T>& qd, const TV<T>& tau) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    auto S = Slots<V6<T>, N>::make(n_);
    auto c = Slots<V6<T>, N>::make(n_);
    auto U = Slots<V6<T>, N>::make(n_);
    auto pA = Slots<V6<T>, N>::make(n_);
    auto IA = Slots<M6<T>, N>::make(n_);
    link_frames(q, frames.data());
    TV<T> D(n_), u = tau - friction_torque<T>(qd);
    V6<T> v = V6<T>::Zero();
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      S[i] = motion_axis(i, frames[i]);
      const V3<T> w_prev = v.template head<3>();
      const V6<T> vJ = S[i] * qd(i);
      v += vJ;
      c[i] = cross_motion<T>(v, vJ);
      const SpatialInertia<T> I = world_inertia<T>(i, frames[i]);
      IA[i] = I.matrix();
      pA[i] = cross_force<T>(v, I * v);
      const T Im(j.rotor_inertia), kr(j.gear_ratio);
      D(i) = kr * kr * Im;
      U[i].setZero();
      if (!j.armature_only) {
        const V3<T> z = world_axis(i, frames[i]);
        U[i].template head<3>() = (kr * Im) * z;
        if (i > 0) {
          const V3<T> wm = w_prev + (kr * qd(i)) * z;
          IA[i - 1].template topLeftCorner<3, 3>() += Im * z * z.transpose();
          pA[i - 1].template head<3>() += (Im * z.dot(wm)) * wm.cross(z);
        }
      }
    }
    for (int i = n_ - 1; i >= 0; --i) {
      const V6<T> IS = IA[i] * S[i];
      const V6<T> pc = pA[i] + IA[i] * c[i];
      U[i] += IS;
      D(i) += S[i].dot(IS);
      u(i) -= S[i].dot(pc);
      if (i > 0) {
        IA[i - 1] += IA[i] - (U[i] / D(i)) * U[i].transpose();
        pA[i - 1] += pc + U[i] * (u(i) / D(i));
      }
    }
    TV<T> qdd(n_);
    V6<T> a = V6<T>::Zero();
    a.template tail<3>() = -gravity_.template cast<T>();
    for (int i = 0; i < n_; ++i) {
      qdd(i) = (u(i) - U[i].dot(a)) / D(i);
      a += S[i] * qdd(i) + c[i];
    }
    return qdd;
  }

  //! Kinetic energy T = ½ q̇ᵀ B(q) q̇ [J] (links and rotors).
  template <typename T>
  T kinetic_energy(const TV<T>& q, const TV<T>& qd) const {
    return T(0.5) * qd.dot(inertia_matrix(q) * qd);
  }

  //! Potential energy U = −Σ_i m_i gᵀ c_i [J] (zero at the base origin).
  template <typename T>
  T potential_energy(const TV<T>& q) const {
    auto frames = chain_detail::Slots<FramePose<T>, N>::make(n_);
    link_frames(q, frames.data());
    T U(0);
    const chain_detail::V3<T> g = gravity_.template cast<T>();
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      const chain_detail::V3<T> h = frames[i].rotation * j.first_moment.template cast<T>() +
                                    T(j.mass) * frames[i].position;
      U -= g.dot(h);
    }
    return U;
  }

  //! Regressor Y(q, q̇, q̈) with τ = Y π (π from `parameters()`). Link i's Newton–Euler
  //! wrench in its own frame is linear in its 10 parameters, f_i = Ψ(a_i, v_i) π_i with
  //!   n = K(α) I + [ω]× K(ω) I + h × (a + ω × v),   f = m (a + ω × v) + α × h + ω × (ω × h)
  //! (α, a, ω, v the link frame's spatial acceleration and velocity, K(u) I = I_O u), and
  //! τ_j = Σ_{i ≥ j} S_j⁽ⁱ⁾ᵀ f_i with S_j⁽ⁱ⁾ joint j's axis in frame i (Atkeson, An,
  //! Hollerbach 1986). Rotor, viscous and Coulomb columns follow from `inverse_dynamics`.
  template <typename T>
  Matrix<T, N, kNumParameters> regressor(const TV<T>& q, const TV<T>& qd, const TV<T>& qdd) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    auto S = Slots<V6<T>, N>::make(n_);
    link_frames(q, frames.data());
    Matrix<T, N, kNumParameters> Y = Matrix<T, N, kNumParameters>::Zero(n_, num_parameters());
    V6<T> v = V6<T>::Zero(), a = V6<T>::Zero();
    a.template tail<3>() = -gravity_.template cast<T>();
    auto skew = [](const V3<T>& w) {
      M3<T> K;
      K << T(0), -w(2), w(1), w(2), T(0), -w(0), -w(1), w(0), T(0);
      return K;
    };
    auto Kmat = [](const V3<T>& u) {
      Eigen::Matrix<T, 3, 6> K = Eigen::Matrix<T, 3, 6>::Zero();
      K(0, 0) = u(0); K(0, 1) = u(1); K(0, 2) = u(2);
      K(1, 1) = u(0); K(1, 3) = u(1); K(1, 4) = u(2);
      K(2, 2) = u(0); K(2, 4) = u(1); K(2, 5) = u(2);
      return K;
    };
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      S[i] = motion_axis(i, frames[i]);
      const T kr(j.gear_ratio);
      const V3<T> z = world_axis(i, frames[i]);
      // Rotor i (unit I_m), carried by link i−1.
      const int col_rotor = 10 * n_ + i;
      if (j.armature_only) {
        Y(i, col_rotor) = kr * kr * qdd(i);
      } else {
        const V3<T> w_prev = v.template head<3>();
        const V3<T> wm = w_prev + kr * qd(i) * z;
        const T axial_acc = z.dot(V3<T>(a.template head<3>())) + kr * qdd(i);
        const V3<T> moment = axial_acc * z + z.dot(wm) * wm.cross(z);
        Y(i, col_rotor) = kr * axial_acc;
        for (int jj = 0; jj < i; ++jj) Y(jj, col_rotor) = V3<T>(S[jj].template head<3>()).dot(moment);
      }
      const V6<T> vJ = S[i] * qd(i);
      v += vJ;
      a += S[i] * qdd(i) + cross_motion<T>(v, vJ);
      // Link frame quantities: ω^L = Rᵀ ω, v^L = Rᵀ (v_O + ω × p).
      const M3<T>& R = frames[i].rotation;
      const V3<T>& p = frames[i].position;
      auto to_link = [&](const V6<T>& m, V3<T>* ang, V3<T>* lin) {
        const V3<T> w = m.template head<3>();
        *ang = R.transpose() * w;
        *lin = R.transpose() * (V3<T>(m.template tail<3>()) + w.cross(p));
      };
      V3<T> w, vl, al, av;
      to_link(v, &w, &vl);
      to_link(a, &al, &av);
      const V3<T> acc = av + w.cross(vl);
      Eigen::Matrix<T, 6, 10> Psi = Eigen::Matrix<T, 6, 10>::Zero();
      Psi.template block<3, 3>(0, 1) = -skew(acc);
      Psi.template block<3, 6>(0, 4) = Kmat(al) + skew(w) * Kmat(w);
      Psi.template block<3, 1>(3, 0) = acc;
      Psi.template block<3, 3>(3, 1) = skew(al) + skew(w) * skew(w);
      for (int jj = 0; jj <= i; ++jj) {
        V3<T> sa, sl;
        to_link(S[jj], &sa, &sl);
        V6<T> s6;
        s6 << sa, sl;
        Y.template block<1, 10>(jj, 10 * i) = s6.transpose() * Psi;
      }
      const T t = smoothed_sign(qd(i), joint(i).coulomb_width);
      Y(i, 11 * n_ + i) = qd(i);
      Y(i, 12 * n_ + i) = T(0.5) * (t + t * t);
      Y(i, 13 * n_ + i) = T(0.5) * (t - t * t);
    }
    return Y;
  }

 private:
  template <typename S2, int N2>
  friend class SerialChain;

  //! Joint i's axis z_i in the base frame (also the rotor's axis).
  template <typename T>
  chain_detail::V3<T> world_axis(int i, const FramePose<T>& f) const {
    return f.rotation * joint(i).axis.template cast<T>();
  }

  template <typename T>
  chain_detail::V6<T> motion_axis(int i, const FramePose<T>& f) const {
    chain_detail::V6<T> S;
    const chain_detail::V3<T> z = f.rotation * joint(i).axis.template cast<T>();
    if (joint(i).type == JointType::kPrismatic) {
      S << chain_detail::V3<T>::Zero(), z;
    } else {
      S << z, f.position.cross(z);
    }
    return S;
  }

  //! Link i's spatial inertia in world coordinates: h = R h_L + m p,
  //! I_O = R I_L Rᵀ + m (pᵀp 1 − p pᵀ) − [p]×[R h_L]× − [R h_L]×[p]× (parallel axis about O).
  template <typename T>
  chain_detail::SpatialInertia<T> world_inertia(int i, const FramePose<T>& f) const {
    using namespace chain_detail;
    const Joint& j = joint(i);
    const M3<T>& R = f.rotation;
    const V3<T>& p = f.position;
    const T m(j.mass);
    const V3<T> hr = R * j.first_moment.template cast<T>();
    SpatialInertia<T> I;
    I.m = m;
    I.h = hr + m * p;
    // I_O = R I_L Rᵀ + m(|p|² 1 − p pᵀ) + (2 pᵀhr 1 − p hrᵀ − hr pᵀ).
    const T phr = p.dot(hr);
    I.I = R * j.inertia_origin.template cast<T>() * R.transpose() - m * p * p.transpose() -
          p * hr.transpose() - hr * p.transpose();
    const T diag = m * p.squaredNorm() + T(2) * phr;
    I.I(0, 0) += diag;
    I.I(1, 1) += diag;
    I.I(2, 2) += diag;
    return I;
  }

  template <typename T>
  void add_rotor_inertia(const FramePose<T>* frames, const chain_detail::V6<T>* S, TM<T>& B) const {
    for (int i = 0; i < n_; ++i) {
      const Joint& ji = joint(i);
      const T Im(ji.rotor_inertia), kr(ji.gear_ratio);
      B(i, i) += kr * kr * Im;
      if (ji.armature_only) continue;
      const chain_detail::V3<T> z = world_axis(i, frames[i]);
      for (int a = 0; a < i; ++a) {
        const T r_a = z.dot(chain_detail::V3<T>(S[a].template head<3>()));
        B(a, i) += Im * kr * r_a;
        B(i, a) += Im * kr * r_a;
        for (int b = 0; b < i; ++b) {
          B(a, b) += Im * r_a * z.dot(chain_detail::V3<T>(S[b].template head<3>()));
        }
      }
    }
  }

  template <typename T>
  TV<T> rnea(const TV<T>& q, const TV<T>& qd, const TV<T>& qdd, bool with_gravity,
             bool with_velocity) const {
    using namespace chain_detail;
    auto frames = Slots<FramePose<T>, N>::make(n_);
    auto S = Slots<V6<T>, N>::make(n_);
    auto f = Slots<V6<T>, N>::make(n_);
    link_frames(q, frames.data());
    V6<T> v = V6<T>::Zero(), a = V6<T>::Zero();
    if (with_gravity) a.template tail<3>() = -gravity_.template cast<T>();
    TV<T> tau(n_);
    for (int i = 0; i < n_; ++i) {
      const Joint& j = joint(i);
      S[i] = motion_axis(i, frames[i]);
      // Rotor i rides on link i−1: ω_m = ω_{i−1} + k_r q̇_i z_i,
      // zᵀ ω̇_m = zᵀ ω̇_{i−1} + k_r q̈_i; its moment I_m z (zᵀ ω̇_m) + ω_m × I_m z (zᵀ ω_m).
      const T Im(j.rotor_inertia), kr(j.gear_ratio);
      const V3<T> z = world_axis(i, frames[i]);
      V3<T> rotor_moment = V3<T>::Zero();
      if (j.armature_only) {
        tau(i) = kr * kr * Im * qdd(i);
      } else {
        const V3<T> w_prev = v.template head<3>();
        const V3<T> wm = w_prev + kr * qd(i) * z;
        const T axial_acc = z.dot(V3<T>(a.template head<3>())) + kr * qdd(i);
        rotor_moment = Im * axial_acc * z + (Im * z.dot(wm)) * wm.cross(z);
        tau(i) = kr * Im * axial_acc;
      }
      const V6<T> vJ = S[i] * qd(i);
      v += vJ;
      a += S[i] * qdd(i) + cross_motion<T>(v, vJ);
      const SpatialInertia<T> I = world_inertia<T>(i, frames[i]);
      f[i] = I * a;
      if (with_velocity) f[i] += cross_force<T>(v, I * v);
      // Rotor i's moment acts on link i−1 (the base for i = 0).
      if (i > 0) f[i - 1].template head<3>() += rotor_moment;
    }
    for (int i = n_ - 1; i >= 0; --i) {
      tau(i) += S[i].dot(f[i]);
      if (i > 0) f[i - 1] += f[i];
    }
    if (with_velocity) tau += friction_torque<T>(qd);
    return tau;
  }

  int n_ = N == Eigen::Dynamic ? 0 : N;
  typename chain_detail::Slots<Joint, N>::type joints_{};
  Eigen::Matrix<Scalar, 3, 3> tool_rotation_ = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Eigen::Matrix<Scalar, 3, 1> tool_position_ = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Eigen::Matrix<Scalar, 3, 1> gravity_ = Eigen::Matrix<Scalar, 3, 1>(Scalar(0), Scalar(0), Scalar(-9.81));
  JointLimits<N> limits_;
  std::vector<std::string> names_;
  std::string source_;
};

}  // namespace robotune
