#include "robotune/tuning/chain_gain_space.hpp"

#include <cmath>

#include "robotune/error.hpp"

namespace robotune {

std::vector<FreeGain> default_chain_free_gains(ControllerType controller) {
  std::vector<FreeGain> out{{"kp_shared", 10.0, 5000.0, true}, {"kd_shared", 1.0, 500.0, true}};
  if (controller == ControllerType::kRobust) {
    out.push_back({"rho", 1.0, 1000.0, true});
    out.push_back({"eps", 1e-3, 1.0, true});
  }
  return out;
}

ChainGainSpace::ChainGainSpace(const std::vector<FreeGain>& free, int joints, const ChainGains& baseline,
                               ControllerType controller)
    : joints_(joints),
      params_(expand_free_gains(free.empty() ? default_chain_free_gains(controller) : free, joints)),
      baseline_(baseline) {
  if (baseline.kp.size() != joints || baseline.kd.size() != joints)
    throw Error("ChainGainSpace: baseline gains of " + std::to_string(baseline.kp.size()) + " joints for a chain of " +
                std::to_string(joints));
}

std::vector<double> ChainGainSpace::slots(const ChainGains& g) const {
  const int n = joints_;
  std::vector<double> s(static_cast<std::size_t>(gain_slot_count(n)));
  for (int i = 0; i < n; ++i) {
    s[static_cast<std::size_t>(i)] = g.kp(i);
    s[static_cast<std::size_t>(n + i)] = g.kd(i);
  }
  s[static_cast<std::size_t>(2 * n)] = g.rho;
  s[static_cast<std::size_t>(2 * n + 1)] = g.eps;
  s[static_cast<std::size_t>(2 * n + 2)] = g.p_scale;
  return s;
}

Eigen::VectorXd ChainGainSpace::to_x(const ChainGains& gains) const {
  const std::vector<double> s = slots(gains);
  return gains_to_x(params_, s.data());
}

ChainGains ChainGainSpace::to_gains(const Eigen::VectorXd& x) const {
  ChainGains g = baseline_;
  assign_slots(slot_values(x.data()), g);
  return g;
}

}  // namespace robotune
