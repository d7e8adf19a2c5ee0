#pragma once
//! Joint-space controllers (spec §7) behind one small interface:
//!
//!   Vector torque(const JointSetpoint& r, const Vector& q, const Vector& qd) const;
//!
//! with q̃ = q_d − q and the controller's own model B̂(q), n̂(q, q̇) = Ĉ q̇ + F̂ q̇ + ĝ:
//!
//!   PD + gravity compensation:  u = K_P q̃ + K_D q̃̇ + ĝ(q)
//!   inverse dynamics:           u = B̂(q) y + n̂(q, q̇),  y = q̈_d + K_D q̃̇ + K_P q̃
//!   robust (sliding mode):      y = q̈_d + K_D q̃̇ + K_P q̃ + w,  z = Dᵀ Q ξ, ξ = [q̃; q̃̇],
//!                               w = ρ z/‖z‖ if ‖z‖ ≥ ε, else ρ z/ε,
//!                               Q ≻ 0 from Hᵀ Q + Q H = −P, H = [0 I; −K_P −K_D].
//!
//! Templated on Scalar so that ceres::Jet gains give exact derivatives of a whole run; the
//! controller's model keeps double parameters and is evaluated on Scalar states.

#include <cmath>
#include <string>
#include <variant>

#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/control/controller_type.hpp"
#include "robotune/control/lyapunov.hpp"
#include "robotune/model/model.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! Controller gains; diagonal K_P, K_D, and P = p_scale · I.
template <typename Scalar, int N>
struct ControllerGains {
  Vector<Scalar, N> kp = Vector<Scalar, N>::Constant(Scalar(100.0));  //!< K_P [1/s²]
  Vector<Scalar, N> kd = Vector<Scalar, N>::Constant(Scalar(20.0));   //!< K_D [1/s]
  Scalar rho = Scalar(70.0);     //!< robust amplitude ρ
  Scalar eps = Scalar(0.06);     //!< boundary layer ε
  Scalar p_scale = Scalar(1.0);  //!< P = p_scale · I
};

//! q̃ = q_d − q and q̃̇ = q̇_d − q̇ of a setpoint against a (Scalar) state.
template <typename Scalar, int N>
struct TrackingError {
  Vector<Scalar, N> e, ed;
  TrackingError(const JointSetpoint<N>& r, const Vector<Scalar, N>& q, const Vector<Scalar, N>& qd)
      : e(r.q.template cast<Scalar>() - q), ed(r.qd.template cast<Scalar>() - qd) {}
  //! y = q̈_d + K_D q̃̇ + K_P q̃.
  Vector<Scalar, N> outer_loop(const JointSetpoint<N>& r, const Vector<Scalar, N>& kp,
                               const Vector<Scalar, N>& kd) const {
    return r.qdd.template cast<Scalar>() + kd.cwiseProduct(ed) + kp.cwiseProduct(e);
  }
};

template <class Model, typename Scalar>
class PdGravityController {
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
 public:
  static constexpr int N = Model::kDof;
  using V = Vector<Scalar, N>;
  PdGravityController(const Model& model, const ControllerGains<Scalar, N>& gains)
      : model_(model), gains_(gains) {}
  V torque(const JointSetpoint<N>& r, const V& q, const V& qd) const {
    const TrackingError<Scalar, N> t(r, q, qd);
    return gains_.kp.cwiseProduct(t.e) + gains_.kd.cwiseProduct(t.ed) + model_.gravity_torque(q);
  }

 private:
  Model model_;
  ControllerGains<Scalar, N> gains_;
};

template <class Model, typename Scalar>
class InverseDynamicsController {
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
 public:
  static constexpr int N = Model::kDof;
  using V = Vector<Scalar, N>;
  InverseDynamicsController(const Model& model, const ControllerGains<Scalar, N>& gains)
      : model_(model), gains_(gains) {}
  V torque(const JointSetpoint<N>& r, const V& q, const V& qd) const {
    const TrackingError<Scalar, N> t(r, q, qd);
    return model_.inverse_dynamics(q, qd, V(t.outer_loop(r, gains_.kp, gains_.kd)));
  }

 private:
  Model model_;
  ControllerGains<Scalar, N> gains_;
};

template <class Model, typename Scalar>
class RobustController {
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
 public:
  static constexpr int N = Model::kDof;
  using V = Vector<Scalar, N>;
  RobustController(const Model& model, const ControllerGains<Scalar, N>& gains)
      : model_(model), gains_(gains) {
    // Diagonal K_P, K_D and P = p I decouple Hᵀ Q + Q H = −P into one 2×2 problem per
    // joint; Dᵀ Q = [Q21 Q22] then has the diagonal blocks q12, q22.
    for (int i = 0; i < N; ++i) {
      const JointLyapunov<Scalar> s = joint_lyapunov(gains.kp(i), gains.kd(i), gains.p_scale);
      q12_(i) = s.q12;
      q22_(i) = s.q22;
    }
  }

  //! The robust term w(q̃, q̃̇).
  V robust_term(const V& e, const V& ed) const {
    using std::sqrt;
    const V z = q12_.cwiseProduct(e) + q22_.cwiseProduct(ed);
    const Scalar n2 = z.squaredNorm();
    if (n2 >= gains_.eps * gains_.eps) return (gains_.rho / sqrt(n2)) * z;
    return (gains_.rho / gains_.eps) * z;
  }

  V torque(const JointSetpoint<N>& r, const V& q, const V& qd) const {
    const TrackingError<Scalar, N> t(r, q, qd);
    return model_.inverse_dynamics(q, qd, V(t.outer_loop(r, gains_.kp, gains_.kd) + robust_term(t.e, t.ed)));
  }

  const V& q12() const { return q12_; }
  const V& q22() const { return q22_; }

 private:
  Model model_;
  ControllerGains<Scalar, N> gains_;
  V q12_, q22_;
};

//! One of the controllers, chosen at run time.
template <class Model, typename Scalar>
using AnyController = std::variant<PdGravityController<Model, Scalar>,
                                   InverseDynamicsController<Model, Scalar>,
                                   RobustController<Model, Scalar>>;

template <class Model, typename Scalar>
AnyController<Model, Scalar> make_controller(ControllerType type, const Model& model,
                                             const ControllerGains<Scalar, Model::kDof>& gains) {
  switch (type) {
    case ControllerType::kPdGravity:
      return PdGravityController<Model, Scalar>(model, gains);
    case ControllerType::kInverseDynamics:
      return InverseDynamicsController<Model, Scalar>(model, gains);
    case ControllerType::kRobust:
    default:
      return RobustController<Model, Scalar>(model, gains);
  }
}

}  // namespace robotune
