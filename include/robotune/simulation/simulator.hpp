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

#include <cmath>

#include "robotune/simulation/effort_saturation.hpp"
#include "robotune/simulation/measurement_noise.hpp"
#include "robotune/simulation/run_recorder.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulation_result.hpp"

namespace robotune {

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
