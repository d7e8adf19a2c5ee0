#pragma once
//! The free gains of a tuning problem and the optimizer's coordinates x: each free
//! parameter is a gain (or a gain shared by all joints) with bounds, optimized as log10 of
//! the gain on a log scale, else as the gain itself.
//!
//! Gain slots: kp1..kp4 (0–3), kd1..kd4 (4–7), rho (8), eps (9), p_scale (10).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/control/controllers.hpp"
#include "robotune/problem/problem.hpp"

namespace robotune {

constexpr int kGainSlots = 11;
//! Gain slots of a controller of n joints: kp1..kpn (0..n−1), kd1..kdn (n..2n−1), rho (2n),
//! eps (2n+1), p_scale (2n+2); the SCARA's kGainSlots for n = 4.
constexpr int gain_slot_count(int joints) { return 2 * joints + 3; }

struct FreeParameter {
  std::string name;        //!< e.g. "kp3", "kd_shared", "rho"
  std::vector<int> slots;  //!< gain slots it sets
  double lower = 0.0, upper = 0.0;  //!< bounds on the gain
  bool log_scale = true;
};

//! The free parameters of `free` for n joints ("kp" → kp1..kpn, "kp_shared" → one parameter
//! on every kp slot, …); throws robotune::Error for a gain listed twice, an unknown name (kpI
//! with I outside 1..n) or bounds in the wrong order.
std::vector<FreeParameter> expand_free_gains(const std::vector<FreeGain>& free, int joints);
//! Optimizer coordinates of the gain slots `slot` (clamped into the bounds).
Eigen::VectorXd gains_to_x(const std::vector<FreeParameter>& params, const double* slot);
//! The lower or upper bounds in optimizer coordinates.
Eigen::VectorXd free_gain_bounds(const std::vector<FreeParameter>& params, bool upper);

class GainSpace {
 public:
  //! Expands `free` ("kp" → kp1..kp4, …); empty: kp and kd per joint, rho and eps with
  //! default bounds. Throws robotune::Error for a gain listed twice or a baseline outside
  //! its bounds' domain.
  GainSpace(const std::vector<FreeGain>& free, const ControllerGains<double, 4>& baseline);

  int size() const { return static_cast<int>(params_.size()); }
  const std::vector<FreeParameter>& parameters() const { return params_; }
  const ControllerGains<double, 4>& baseline() const { return baseline_; }

  //! Optimizer coordinates of `gains` (clamped into the bounds).
  Eigen::VectorXd to_x(const ControllerGains<double, 4>& gains) const;
  Eigen::VectorXd lower() const;
  Eigen::VectorXd upper() const;

  //! The gains at x; the free ones from x, the others from the baseline. With a Jet
  //! Scalar, x_j carries the derivative direction j.
  template <typename Scalar>
  ControllerGains<Scalar, 4> to_gains(const Scalar* x) const {
    using std::pow;
    ControllerGains<Scalar, 4> g;
    Scalar slot[kGainSlots];
    const double base[kGainSlots] = {baseline_.kp(0), baseline_.kp(1), baseline_.kp(2),
                                     baseline_.kp(3), baseline_.kd(0), baseline_.kd(1),
                                     baseline_.kd(2), baseline_.kd(3), baseline_.rho,
                                     baseline_.eps,   baseline_.p_scale};
    for (int s = 0; s < kGainSlots; ++s) slot[s] = Scalar(base[s]);
    for (std::size_t j = 0; j < params_.size(); ++j) {
      const Scalar value = params_[j].log_scale ? pow(Scalar(10.0), x[j]) : x[j];
      for (int s : params_[j].slots) slot[s] = value;
    }
    for (int i = 0; i < 4; ++i) {
      g.kp(i) = slot[i];
      g.kd(i) = slot[4 + i];
    }
    g.rho = slot[8];
    g.eps = slot[9];
    g.p_scale = slot[10];
    return g;
  }

 private:
  std::vector<FreeParameter> params_;
  ControllerGains<double, 4> baseline_;
};

//! The default free gains of a robust-controller tuning problem: kp, kd per joint,
//! rho and eps.
std::vector<FreeGain> default_free_gains(ControllerType controller);

//! Parses a --free list such as "kp,kd,rho,eps", with the bounds of `known` where it names
//! the same gain and the defaults otherwise.
std::vector<FreeGain> parse_free_list(const std::string& list, const std::vector<FreeGain>& known,
                                      ControllerType controller);

}  // namespace robotune
