#pragma once
//! The recorder of a closed-loop run: metrics at the nodes, divergence, joint limits and
//! stop requests; shared by the fixed-step (simulator.hpp) and adaptive (dopri5.hpp)
//! integrators.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "robotune/io/interrupt.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulation_result.hpp"

namespace robotune {

namespace simulation_detail {
//! Whether a plant has the SCARA's operational coordinates `forward_kinematics(q)` (one per
//! joint: x y z φ); a serial chain has only its tool pose.
template <class Plant, class = void>
struct has_forward_kinematics : std::false_type {};
template <class Plant>
struct has_forward_kinematics<Plant, std::void_t<decltype(std::declval<const Plant&>().forward_kinematics(
                                         std::declval<Vector<double, Plant::kDof>>()))>> : std::true_type {};

//! |p_d − p| [m] and the angle of R_dᵀ R [rad] of a tool pose against its desired pose.
inline std::pair<double, double> pose_error(const FramePose<double>& desired, const FramePose<double>& actual) {
  const double c = 0.5 * ((desired.rotation.transpose() * actual.rotation).trace() - 1.0);
  return {(desired.position - actual.position).norm(), std::acos(std::max(-1.0, std::min(1.0, c)))};
}
}  // namespace simulation_detail

//! Accumulates the metrics at the nodes and checks divergence and joint limits; shared by
//! the fixed-step and adaptive integrators.
template <class Plant, typename Scalar, int N>
class RunRecorder {
 public:
  using V = Vector<Scalar, N>;
  RunRecorder(const Plant& plant, const SimulationSettings<N>& settings, double step,
              int steps, SimulationResult<Scalar, N>& result)
      : plant_(plant), s_(settings), h_(step), steps_(steps), r_(result) {
    if (settings.record_log) r_.log.reserve(static_cast<std::size_t>(steps) + 1);
  }

  //! Records node k with the applied torque τ and the unsaturated command u; false when
  //! the run must stop. x_d: the SCARA's operational setpoint [x y z φ]; pose_d: a chain's
  //! desired tool pose (nullptr: none, the joint-space path of a chain).
  bool record(int k, const V& q, const V& qd, const JointSetpoint<N>& sp,
              const Vector<double, N>& x_d, const V& tau, const V& u,
              const FramePose<double>* pose_d = nullptr) {
    using std::abs;
    const double t = k * h_;
    const auto& lim = plant_.joint_limits();
    if (stop_requested()) {  // polled at every node: Ctrl-C acts within one step
      r_.status = SimulationStatus::kInterrupted;
      r_.end_time = t;
      r_.steps = k;
      r_.message = "interrupted by " + stop_signal_name() + " at t = " + std::to_string(t) + " s";
      return false;
    }
    bool finite = true;
    double largest = 0.0;
    for (int i = 0; i < N; ++i) {
      const double qi = value_of(q(i)), vi = value_of(qd(i));
      finite = finite && std::isfinite(qi) && std::isfinite(vi);
      largest = std::max({largest, std::abs(qi), std::abs(vi)});
    }
    if (!finite || largest > s_.divergence_threshold) {
      r_.status = SimulationStatus::kDiverged;
      r_.end_time = t;  // where the run stopped; the sums cover the nodes before t
      r_.steps = k;
      std::ostringstream m;
      m << "diverged at t = " << t << " s ("
        << (finite ? "|state| = " + std::to_string(largest) + " above the threshold " +
                         std::to_string(s_.divergence_threshold)
                   : std::string("non-finite state"))
        << ")";
      r_.message = m.str();
      return false;
    }
    r_.end_time = t;
    r_.steps = k;
    const V e = sp.q.template cast<Scalar>() - q;
    const V ed = sp.qd.template cast<Scalar>() - qd;
    Vector<Scalar, N> x = Vector<Scalar, N>::Zero();
    Metrics<Scalar, N>& m = r_.metrics;
    if constexpr (simulation_detail::has_forward_kinematics<Plant>::value) {
      x = plant_.forward_kinematics(q);
      for (int i = 0; i < N; ++i) {
        const Scalar xe = abs(Scalar(x_d(i)) - x(i));
        if (xe > m.max_abs_op_error(i)) m.max_abs_op_error(i) = xe;
      }
    } else if (pose_d != nullptr) {
      const Vector<double, N> qv = q.unaryExpr([](const Scalar& v) { return value_of(v); });
      const auto [ep, eo] = simulation_detail::pose_error(*pose_d, plant_.template tool_pose<double>(qv));
      m.max_position_error = std::max(m.max_position_error, ep);
      m.max_orientation_error = std::max(m.max_orientation_error, eo);
    }
    const double w = (k == 0 || k == steps_) ? 0.5 * h_ : h_;
    bool saturated = false;
    for (int i = 0; i < N; ++i) {
      if (abs(e(i)) > m.max_abs_joint_error(i)) m.max_abs_joint_error(i) = abs(e(i));
      if (abs(tau(i)) > m.peak_torque(i)) m.peak_torque(i) = abs(tau(i));
      if (abs(u(i)) > m.peak_command(i)) m.peak_command(i) = abs(u(i));
      sum_e2_(i) += w * e(i) * e(i);
      sum_tau2_(i) += w * tau(i) * tau(i);
      const double limit = lim.effort[i];
      m.tracking_term += w * s_.cost.weights(i) * e(i) * e(i);
      if (std::isfinite(limit)) {
        m.effort_term += w * (tau(i) / limit) * (tau(i) / limit);
        saturated = saturated || std::abs(value_of(tau(i))) >= limit * (1.0 - 1e-12);
      }
      if (k > 0) m.chattering(i) += abs(tau(i) - last_tau_(i));
    }
    if (saturated) m.saturation_time += Scalar(w);
    last_tau_ = tau;
    if (s_.record_log) {
      LogRow<N> row;
      row.t = t;
      for (int i = 0; i < N; ++i) {
        row.q_d(i) = sp.q(i);
        row.q(i) = value_of(q(i));
        row.qd(i) = value_of(qd(i));
        row.e(i) = value_of(e(i));
        row.ed(i) = value_of(ed(i));
        row.tau(i) = value_of(tau(i));
        row.x_d(i) = x_d(i);
        row.x(i) = value_of(x(i));
      }
      r_.log.push_back(row);
    }
    for (int i = 0; i < N; ++i) {
      const double qi = value_of(q(i));
      const double out = std::max(lim.lower[i] - qi, qi - lim.upper[i]);
      if (out > 1e-9) {
        if (r_.limit_joint < 0) {
          r_.limit_joint = i;
          r_.limit_time = t;
        }
        r_.limit_excursion = std::max(r_.limit_excursion, out);
        if (s_.stop_at_joint_limit) {
          r_.status = SimulationStatus::kJointLimit;
          std::ostringstream msg;
          msg << "joint " << i + 1 << " left its limits [" << lim.lower[i] << ", "
              << lim.upper[i] << "] at t = " << t << " s (q = " << qi << ")";
          r_.message = msg.str();
          return false;
        }
      }
    }
    return true;
  }

  //! Completes the metrics over the horizon T = steps · h.
  void finish() {
    using std::sqrt;
    const double T = steps_ * h_;
    Metrics<Scalar, N>& m = r_.metrics;
    for (int i = 0; i < N; ++i) {
      m.rms_joint_error(i) = sum_e2_(i) > Scalar(0) ? sqrt(sum_e2_(i) / T) : Scalar(0);
      m.rms_torque(i) = sum_tau2_(i) > Scalar(0) ? sqrt(sum_tau2_(i) / T) : Scalar(0);
      m.chattering(i) /= T;
    }
    m.tracking_term /= T;
    m.effort_term /= T;
    m.chattering_term = Scalar(0);
    for (int i = 0; i < N; ++i)
      if (std::isfinite(plant_.joint_limits().effort[i]))
        m.chattering_term += m.chattering(i) / plant_.joint_limits().effort[i];
    m.cost = m.tracking_term + s_.cost.effort_weight * m.effort_term +
             s_.cost.chattering_weight * m.chattering_term;
  }

 private:
  const Plant& plant_;
  const SimulationSettings<N>& s_;
  double h_;
  int steps_;
  SimulationResult<Scalar, N>& r_;
  V sum_e2_ = V::Zero(), sum_tau2_ = V::Zero(), last_tau_ = V::Zero();
};

}  // namespace robotune
