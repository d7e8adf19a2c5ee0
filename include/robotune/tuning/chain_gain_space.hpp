#pragma once
//! The free gains of a chain's tuning problem (issue 13 item 6): the GainSpace of the SCARA
//! sized by the chain's joint count n, with gain slots kp1..kpn, kd1..kdn, rho, eps and
//! p_scale (gain_space.hpp). The default free gains of a chain are one K_P and one K_D
//! shared by every joint (and ρ, ε for the robust controller): per-joint gains on a
//! 7-joint arm give a derivative-free optimizer 16 dimensions for its budget.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/control/controllers.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/tuning/gain_space.hpp"

namespace robotune {

//! Controller gains of n joints, sized at run time.
struct ChainGains {
  Eigen::VectorXd kp, kd;
  double rho = 70.0, eps = 0.06, p_scale = 1.0;

  static ChainGains uniform(int joints, double kp, double kd) {
    ChainGains g;
    g.kp = Eigen::VectorXd::Constant(joints, kp);
    g.kd = Eigen::VectorXd::Constant(joints, kd);
    return g;
  }
  //! The fixed-size gains of the controllers (N = kp.size()).
  template <int N>
  ControllerGains<double, N> fixed() const {
    ControllerGains<double, N> g;
    g.kp = kp;
    g.kd = kd;
    g.rho = rho;
    g.eps = eps;
    g.p_scale = p_scale;
    return g;
  }
};

//! kp_shared and kd_shared, and rho, eps for the robust controller, with the SCARA's default bounds.
std::vector<FreeGain> default_chain_free_gains(ControllerType controller);

class ChainGainSpace {
 public:
  //! `free` empty: default_chain_free_gains(controller). Throws robotune::Error as
  //! expand_free_gains does.
  ChainGainSpace(const std::vector<FreeGain>& free, int joints, const ChainGains& baseline,
                 ControllerType controller = ControllerType::kRobust);

  int size() const { return static_cast<int>(params_.size()); }
  int joints() const { return joints_; }
  const std::vector<FreeParameter>& parameters() const { return params_; }
  const ChainGains& baseline() const { return baseline_; }
  Eigen::VectorXd to_x(const ChainGains& gains) const;
  Eigen::VectorXd lower() const { return free_gain_bounds(params_, false); }
  Eigen::VectorXd upper() const { return free_gain_bounds(params_, true); }
  //! The gains at x: the free ones from x, the others from the baseline.
  ChainGains to_gains(const Eigen::VectorXd& x) const;
  //! The same in Scalar and fixed size N = joints(): with Jets x carries the derivative
  //! directions, so that a run's cost gets its exact gradient in x (chain_job.hpp).
  template <typename Scalar, int N>
  ControllerGains<Scalar, N> to_gains(const Scalar* x) const {
    ControllerGains<Scalar, N> g;
    assign_slots(slot_values(x), g);
    return g;
  }

 private:
  // The gain slots at x: the free ones from x (10^x on a log scale), the others the baseline's.
  template <typename Scalar>
  std::vector<Scalar> slot_values(const Scalar* x) const {
    using std::pow;
    const std::vector<double> base = slots(baseline_);
    std::vector<Scalar> s;
    s.reserve(base.size());
    for (double b : base) s.emplace_back(b);
    for (std::size_t j = 0; j < params_.size(); ++j) {
      const Scalar value = params_[j].log_scale ? Scalar(pow(Scalar(10.0), x[j])) : x[j];
      for (int slot : params_[j].slots) s[static_cast<std::size_t>(slot)] = value;
    }
    return s;
  }
  // Slots kp1..kpn, kd1..kdn, rho, eps, p_scale into the gains g (ChainGains or ControllerGains).
  template <typename Scalar, class Gains>
  void assign_slots(const std::vector<Scalar>& s, Gains& g) const {
    const int n = joints_;
    for (int i = 0; i < n; ++i) {
      g.kp(i) = s[static_cast<std::size_t>(i)];
      g.kd(i) = s[static_cast<std::size_t>(n + i)];
    }
    g.rho = s[static_cast<std::size_t>(2 * n)];
    g.eps = s[static_cast<std::size_t>(2 * n + 1)];
    g.p_scale = s[static_cast<std::size_t>(2 * n + 2)];
  }
  std::vector<double> slots(const ChainGains& g) const;
  int joints_ = 0;
  std::vector<FreeParameter> params_;
  ChainGains baseline_;
};

}  // namespace robotune
