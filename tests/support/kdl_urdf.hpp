#pragma once
// Orocos KDL reading a URDF through kdl_parser: the independent oracle of the chain tests
// and the KDL peer of the chain benchmarks. KDL models no motors and no friction; compare
// with a chain whose motors and friction are stripped (strip_motors_and_friction).

#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

namespace robotune::test {

//! The KDL chain from `base` to `tip` of a URDF file (or of URDF text with from_string).
inline KDL::Chain kdl_chain_from_urdf(const std::string& urdf, const std::string& base,
                                      const std::string& tip, bool from_string = false) {
  KDL::Tree tree;
  const bool ok = from_string ? kdl_parser::treeFromString(urdf, tree)
                              : kdl_parser::treeFromFile(urdf, tree);
  if (!ok) throw std::runtime_error("kdl_parser could not read " + (from_string ? "the URDF text" : urdf));
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain))
    throw std::runtime_error("KDL: no chain from " + base + " to " + tip);
  return chain;
}

//! Every KDL solver of one chain with its buffers; each call copies the state in.
class KdlSolvers {
 public:
  KdlSolvers(const KDL::Chain& chain, const Eigen::Vector3d& gravity)
      : chain_(chain),
        n_(static_cast<int>(chain_.getNrOfJoints())),
        g_(gravity.x(), gravity.y(), gravity.z()),
        fk_(chain_), jac_(chain_), dyn_(chain_, g_), id_(chain_, g_), fd_(chain_, g_),
        q_(n_), qd_(n_), qdd_(n_), tau_(n_), out_(n_), mass_(n_), J_(n_),
        wrenches_(chain_.getNrOfSegments(), KDL::Wrench::Zero()) {}

  int dof() const { return n_; }

  Eigen::Matrix4d tool_pose(const Eigen::VectorXd& q) {
    load(q_, q);
    KDL::Frame f;
    fk_.JntToCart(q_, f);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T(r, c) = f.M(r, c);
      T(r, 3) = f.p(r);
    }
    return T;
  }
  //! Geometric Jacobian at the tool point, base frame, rows vx vy vz ωx ωy ωz.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) {
    load(q_, q);
    jac_.JntToJac(q_, J_);
    return J_.data;
  }
  Eigen::MatrixXd inertia_matrix(const Eigen::VectorXd& q) {
    load(q_, q);
    dyn_.JntToMass(q_, mass_);
    return mass_.data;
  }
  Eigen::VectorXd gravity_torque(const Eigen::VectorXd& q) {
    load(q_, q);
    dyn_.JntToGravity(q_, out_);
    return out_.data;
  }
  //! C(q, q̇) q̇.
  Eigen::VectorXd coriolis_times_qd(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    load(q_, q);
    load(qd_, qd);
    dyn_.JntToCoriolis(q_, qd_, out_);
    return out_.data;
  }
  Eigen::VectorXd inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& qdd) {
    load(q_, q);
    load(qd_, qd);
    load(qdd_, qdd);
    id_.CartToJnt(q_, qd_, qdd_, wrenches_, out_);
    return out_.data;
  }
  Eigen::VectorXd forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& tau) {
    load(q_, q);
    load(qd_, qd);
    load(tau_, tau);
    fd_.CartToJnt(q_, qd_, tau_, wrenches_, out_);
    return out_.data;
  }

  // Raw access for the benchmarks (state already in the JntArrays, no copies timed).
  KDL::ChainIdSolver_RNE& id_solver() { return id_; }
  KDL::ChainFdSolver_RNE& fd_solver() { return fd_; }
  KDL::ChainDynParam& dyn_param() { return dyn_; }
  KDL::Wrenches& wrenches() { return wrenches_; }

 private:
  void load(KDL::JntArray& a, const Eigen::VectorXd& v) const {
    if (v.size() != n_) throw std::runtime_error("KDL: wrong state size");
    a.data = v;
  }
  KDL::Chain chain_;
  int n_;
  KDL::Vector g_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jac_;
  KDL::ChainDynParam dyn_;
  KDL::ChainIdSolver_RNE id_;
  KDL::ChainFdSolver_RNE fd_;
  KDL::JntArray q_, qd_, qdd_, tau_, out_;
  KDL::JntSpaceInertiaMatrix mass_;
  KDL::Jacobian J_;
  KDL::Wrenches wrenches_;
};

}  // namespace robotune::test
