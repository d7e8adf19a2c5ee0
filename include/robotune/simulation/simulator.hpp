#pragma once
//! Closed-loop simulation: the plant B(q) q̈ + n(q, q̇) = τ (the plant's own model, which
//! carries the payload) under a controller that uses its own model, tracking joint
//! setpoints. Fixed-step RK4 on the substeps of a SetpointTable; the controller is
//! continuous (evaluated at every RK4 stage) or sampled with a zero-order hold every
//! `sample_stride` grid steps; τ is clamped to the effort limits; optional Gaussian
//! measurement noise on q and q̇, drawn once per grid step from a seeded generator.
//! Templated on Scalar (double or ceres::Jet): one step allocates nothing.
//! A run that diverges (non-finite or runaway state) or leaves the joint limits (when
//! asked to stop there) ends early with a status; it never throws for numerical reasons.

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "robotune/io/interrupt.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/simulation/metrics.hpp"
#include "robotune/simulation/setpoint_table.hpp"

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

//! kInterrupted: a stop request (SIGINT, SIGTERM; robotune/io/interrupt.hpp) ended the run.
enum class SimulationStatus { kOk, kDiverged, kJointLimit, kInterrupted };
const char* simulation_status_name(SimulationStatus s);

template <int N>
struct SimulationSettings {
  int sample_stride = 0;          //!< 0: continuous controller; m: ZOH every m grid steps
  bool saturate = true;           //!< clamp τ to the effort limits
  Vector<double, N> noise_q = Vector<double, N>::Zero();   //!< std dev on measured q
  Vector<double, N> noise_qd = Vector<double, N>::Zero();  //!< std dev on measured q̇
  unsigned seed = 1;              //!< noise seed
  bool stop_at_joint_limit = true;  //!< false: record the excursion and go on
  double divergence_threshold = 1e6;  //!< |q|, |q̇| above this is a runaway
  bool record_log = false;        //!< keep one LogRow per node
  CostWeights<N> cost;
};

//! One logged node (plain doubles).
template <int N>
struct LogRow {
  double t = 0.0;
  Vector<double, N> q_d, q, qd, e, ed, tau, x_d, x;
};

template <typename Scalar, int N>
struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;         //!< what stopped the run (empty when it ran to the end)
  double end_time = 0.0;       //!< last node reached [s]
  int steps = 0;               //!< grid steps taken
  Metrics<Scalar, N> metrics;
  int limit_joint = -1;        //!< first joint that left its limits (0-based), −1 if none
  double limit_time = 0.0;     //!< when [s]
  double limit_excursion = 0.0;  //!< largest distance outside the limits [rad or m]
  std::vector<LogRow<N>> log;

  bool ok() const { return status == SimulationStatus::kOk; }
  std::string brief_report() const {
    std::ostringstream s;
    s.precision(4);
    s << "simulation " << simulation_status_name(status) << " at t = " << end_time
      << " s: max |q~| = [";
    for (int i = 0; i < N; ++i) s << (i ? " " : "") << value_of(metrics.max_abs_joint_error(i));
    s << "], peak |tau| = [";
    for (int i = 0; i < N; ++i) s << (i ? " " : "") << value_of(metrics.peak_torque(i));
    s << "], cost = " << value_of(metrics.cost);
    if (limit_joint >= 0)
      s << "; joint " << limit_joint + 1 << " left its limits at t = " << limit_time
        << " s by " << limit_excursion;
    if (!message.empty()) s << "; " << message;
    return s.str();
  }
};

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

//! Measurement noise, one draw per grid step.
template <int N>
class MeasurementNoise {
 public:
  MeasurementNoise(const Vector<double, N>& sq, const Vector<double, N>& sqd, unsigned seed)
      : sq_(sq), sqd_(sqd), rng_(seed), active_(sq.any() || sqd.any()) {}
  void draw(Vector<double, N>& nq, Vector<double, N>& nqd) {
    if (!active_) {
      nq.setZero();
      nqd.setZero();
      return;
    }
    for (int i = 0; i < N; ++i) nq(i) = sq_(i) > 0 ? sq_(i) * normal_(rng_) : 0.0;
    for (int i = 0; i < N; ++i) nqd(i) = sqd_(i) > 0 ? sqd_(i) * normal_(rng_) : 0.0;
  }

 private:
  Vector<double, N> sq_, sqd_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool active_;
};

//! τ clamped to ±effort (derivatives vanish where it saturates).
template <typename Scalar, int N>
Vector<Scalar, N> saturate(const Vector<Scalar, N>& tau, const JointLimits<N>& lim) {
  Vector<Scalar, N> out = tau;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(lim.effort[i])) continue;
    if (out(i) > Scalar(lim.effort[i])) out(i) = Scalar(lim.effort[i]);
    if (out(i) < Scalar(-lim.effort[i])) out(i) = Scalar(-lim.effort[i]);
  }
  return out;
}

//! Fixed-step RK4 simulation from (q0, q̇0) over the table's horizon.
template <class Plant, class Controller, typename Scalar>
SimulationResult<Scalar, Plant::kDof> simulate_rk4(
    const Plant& plant, const Controller& controller, const SetpointTable<Plant::kDof>& table,
    const SimulationSettings<Plant::kDof>& settings, const Vector<Scalar, Plant::kDof>& q0,
    const Vector<Scalar, Plant::kDof>& qd0) {
  constexpr int N = Plant::kDof;
  using V = Vector<Scalar, N>;
  SimulationResult<Scalar, N> result;
  RunRecorder<Plant, Scalar, N> recorder(plant, settings, table.step, table.steps, result);
  MeasurementNoise<N> noise(settings.noise_q, settings.noise_qd, settings.seed);
  const auto& lim = plant.joint_limits();
  // u: the controller's command on the measured state; τ: what the actuators apply.
  auto command = [&](const JointSetpoint<N>& sp, const V& q, const V& qd,
                     const Vector<double, N>& nq, const Vector<double, N>& nqd) {
    return controller.torque(sp, V(q + nq.template cast<Scalar>()),
                             V(qd + nqd.template cast<Scalar>()));
  };
  auto applied = [&](const V& u) { return settings.saturate ? saturate<Scalar, N>(u, lim) : u; };
  auto task_node = [&](int k) -> Vector<double, N> {
    if (!table.task_nodes.empty()) return table.task_nodes[k];
    if constexpr (simulation_detail::has_forward_kinematics<Plant>::value)
      return plant.forward_kinematics(table.nodes[k].q);
    return Vector<double, N>::Zero();
  };
  auto task_pose = [&](int k) -> const FramePose<double>* {
    return table.task_poses.empty() ? nullptr : &table.task_poses[static_cast<std::size_t>(k)];
  };

  V q = q0, qd = qd0;
  Vector<double, N> nq, nqd;
  noise.draw(nq, nqd);
  const bool sampled = settings.sample_stride > 0;
  V u_node = command(table.nodes[0], q, qd, nq, nqd);
  V tau_node = applied(u_node);  // also the held torque of a sampled controller
  if (!recorder.record(0, q, qd, table.nodes[0], task_node(0), tau_node, u_node, task_pose(0)))
    return result;
  static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
  for (std::size_t j = 0; j < table.substeps.size(); ++j) {
    const SetpointSubstep<N>& sub = table.substeps[j];
    const double h = sub.h;
    V kq[4], kv[4];
    for (int s = 0; s < 4; ++s) {
      const V qs = s == 0 ? q : V(q + c[s] * h * kq[s - 1]);
      const V vs = s == 0 ? qd : V(qd + c[s] * h * kv[s - 1]);
      const V tau = sampled ? tau_node : applied(command(sub.stage[s], qs, vs, nq, nqd));
      kq[s] = vs;
      kv[s] = plant.forward_dynamics(qs, vs, tau);
    }
    q += h / 6.0 * (kq[0] + 2.0 * kq[1] + 2.0 * kq[2] + kq[3]);
    qd += h / 6.0 * (kv[0] + 2.0 * kv[1] + 2.0 * kv[2] + kv[3]);
    const bool closes_step =
        j + 1 == table.substeps.size() || table.substeps[j + 1].node != sub.node;
    if (!closes_step) continue;
    const int k = sub.node + 1;
    noise.draw(nq, nqd);
    const JointSetpoint<N>& sp = table.nodes[k];
    if (!sampled || k % settings.sample_stride == 0) {
      u_node = command(sp, q, qd, nq, nqd);
      tau_node = applied(u_node);
    }
    if (!recorder.record(k, q, qd, sp, task_node(k), tau_node, u_node, task_pose(k))) break;
  }
  recorder.finish();
  return result;
}

}  // namespace robotune
