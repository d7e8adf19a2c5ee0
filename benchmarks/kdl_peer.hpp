#pragma once
// The seed dynamics computed through Orocos KDL, with the interfaces simulate_rk4 expects,
// so that the closed loop can run on KDL side by side with robotune's closed forms.
// KDL models no rotors and no friction: compare on the chain without them.

#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/control/lyapunov.hpp"
#include "robotune/model/joint_limits.hpp"
#include "support/kdl_scara.hpp"

namespace robotune::bench {

//! The plant through ChainFdSolver_RNE (and ChainFkSolverPos_recursive for the metrics).
class KdlPlant {
 public:
  static constexpr int kDof = 4;
  KdlPlant(const KDL::Chain& chain, const JointLimits<4>& limits, double g0)
      : chain_(chain), limits_(limits), g0_(g0), fd_(chain_, KDL::Vector(0, 0, -g0)), fk_(chain_),
        q_(4), qd_(4), tau_(4), qdd_(4), wrenches_(chain_.getNrOfSegments(), KDL::Wrench::Zero()) {}
  KdlPlant(const KdlPlant& o) : KdlPlant(o.chain_, o.limits_, o.g0_) {}

  const JointLimits<4>& joint_limits() const { return limits_; }
  Vector<double, 4> forward_kinematics(const Vector<double, 4>& q) const {
    for (int i = 0; i < 4; ++i) q_(i) = q(i);
    KDL::Frame f;
    fk_.JntToCart(q_, f);
    double r, p, y;
    f.M.GetRPY(r, p, y);
    return Vector<double, 4>(f.p.x(), f.p.y(), f.p.z(), y);
  }
  Vector<double, 4> forward_dynamics(const Vector<double, 4>& q, const Vector<double, 4>& qd,
                                     const Vector<double, 4>& tau) const {
    for (int i = 0; i < 4; ++i) {
      q_(i) = q(i);
      qd_(i) = qd(i);
      tau_(i) = tau(i);
    }
    fd_.CartToJnt(q_, qd_, tau_, wrenches_, qdd_);
    return Vector<double, 4>(qdd_(0), qdd_(1), qdd_(2), qdd_(3));
  }

 private:
  KDL::Chain chain_;
  JointLimits<4> limits_;
  double g0_ = 9.81;
  mutable KDL::ChainFdSolver_RNE fd_;
  mutable KDL::ChainFkSolverPos_recursive fk_;
  mutable KDL::JntArray q_, qd_, tau_, qdd_;
  mutable KDL::Wrenches wrenches_;
};

//! The robust controller of spec §7 with B̂ y + n̂ = RNE(q, q̇, y) through
//! ChainIdSolver_RNE on the controller's (nominal) chain.
class KdlRobustController {
 public:
  KdlRobustController(const KDL::Chain& chain, double g0, const Vector<double, 4>& kp,
                      const Vector<double, 4>& kd, double rho, double eps)
      : chain_(chain), id_(chain_, KDL::Vector(0, 0, -g0)), kp_(kp), kd_(kd), rho_(rho), eps_(eps),
        q_(4), qd_(4), y_(4), tau_(4), wrenches_(chain_.getNrOfSegments(), KDL::Wrench::Zero()) {
    for (int i = 0; i < 4; ++i) {
      const JointLyapunov<double> s = joint_lyapunov(kp(i), kd(i), 1.0);
      q12_(i) = s.q12;
      q22_(i) = s.q22;
    }
  }
  Vector<double, 4> torque(const JointSetpoint<4>& r, const Vector<double, 4>& q,
                           const Vector<double, 4>& qd) const {
    const Vector<double, 4> e = r.q - q, ed = r.qd - qd;
    const Vector<double, 4> z = q12_.cwiseProduct(e) + q22_.cwiseProduct(ed);
    const double n = z.norm();
    const Vector<double, 4> w = n >= eps_ ? Vector<double, 4>(rho_ / n * z) : Vector<double, 4>(rho_ / eps_ * z);
    const Vector<double, 4> y = r.qdd + kd_.cwiseProduct(ed) + kp_.cwiseProduct(e) + w;
    for (int i = 0; i < 4; ++i) {
      q_(i) = q(i);
      qd_(i) = qd(i);
      y_(i) = y(i);
    }
    id_.CartToJnt(q_, qd_, y_, wrenches_, tau_);
    return Vector<double, 4>(tau_(0), tau_(1), tau_(2), tau_(3));
  }

 private:
  KDL::Chain chain_;
  mutable KDL::ChainIdSolver_RNE id_;
  Vector<double, 4> kp_, kd_, q12_, q22_;
  double rho_, eps_;
  mutable KDL::JntArray q_, qd_, y_, tau_;
  mutable KDL::Wrenches wrenches_;
};

}  // namespace robotune::bench
