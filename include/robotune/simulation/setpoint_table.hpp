#pragma once
//! Joint setpoints computed once per problem for a fixed-step RK4 simulation: the grid
//! steps [k h, (k+1) h] split at the path's breakpoints, and for every substep the
//! setpoint (q_d, q̇_d, q̈_d) at each of its four RK4 stages. A plant integrated on the same
//! substeps then sees exactly the setpoints that an augmented (plant + CLIK) RK4 would,
//! so the exact-model inverse-dynamics error stays at round-off.

#include <array>
#include <sstream>
#include <vector>

#include "robotune/clik/clik.hpp"
#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/clik/substep_grid.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/model/frame_pose.hpp"
#include "robotune/model/model.hpp"

namespace robotune {

template <int N>
struct SetpointSubstep {
  double t = 0.0;  //!< start [s]
  double h = 0.0;  //!< length [s]
  int node = 0;    //!< grid step k it belongs to
  std::array<JointSetpoint<N>, 4> stage;
};

template <int N>
struct SetpointTable {
  double step = 1e-3;  //!< grid step h [s]
  int steps = 0;       //!< number of grid steps (nodes 0..steps)
  std::vector<SetpointSubstep<N>> substeps;
  std::vector<JointSetpoint<N>> nodes;          //!< setpoint at each node
  std::vector<Vector<double, N>> task_nodes;    //!< x_d at each node (operational paths)
  //! A chain's desired tool pose at each node (operational paths of a chain; empty otherwise).
  std::vector<FramePose<double>> task_poses;
};

//! Setpoints from the second-order CLIK integrated at the simulation step.
template <class Model, class Path>
SetpointTable<Model::kDof> clik_setpoint_table(const Model& model, const Path& path,
                                               ClikSettings<Model::kDof> settings,
                                               const Vector<double, Model::kDof>& q0,
                                               double duration, double step) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  settings.order = 2;
  settings.step = step;
  SetpointTable<N> table;
  table.step = step;
  table.steps = step_count(duration, step, "clik setpoints");
  table.nodes.reserve(table.steps + 1);
  table.task_nodes.reserve(table.steps + 1);
  table.substeps.reserve(table.steps + 4 * path.breakpoints().size());
  int node = 0;
  integrate_clik(
      model, path, settings, q0, duration,
      [&](int k, const ClikSample<N>& s, bool) {
        if (!s.q.allFinite() || !s.qd.allFinite() || !s.qdd.allFinite()) return false;
        table.nodes.push_back({s.q, s.qd, s.qdd});
        table.task_nodes.push_back(path.evaluate(k * step).position);
        node = k;
        return true;
      },
      [&](double t, double h, const std::array<JointSetpoint<N>, 4>& stages) {
        table.substeps.push_back({t, h, node, stages});
      });
  if (static_cast<int>(table.nodes.size()) != table.steps + 1) {
    std::ostringstream s;
    s << "the second-order CLIK that makes the setpoints diverged at t = "
      << (table.nodes.size() > 0 ? (table.nodes.size() - 1) * step : 0.0) << " s with the step "
      << step << " s (simulation.step) and K_P = " << settings.kp.maxCoeff() << ", K_D = "
      << settings.kd.maxCoeff() << " (clik.kp, clik.kd): RK4 needs step * sqrt(K_P) well below 2";
    throw NumericalFailure(s.str());
  }
  return table;
}

//! Setpoints from a function of time `at(t)` (exact IK, or a joint-space path), on the
//! same substeps.
template <int N, class At>
SetpointTable<N> timed_setpoint_table(const std::vector<double>& breakpoints, double duration,
                                      double step, At&& at) {
  SetpointTable<N> table;
  table.step = step;
  table.steps = step_count(duration, step, "setpoints");
  table.nodes.reserve(table.steps + 1);
  for (int k = 0; k <= table.steps; ++k) table.nodes.push_back(at(k * step));
  for_each_substep(breakpoints, table.steps, step, [&](int k, double t, double h) {
    SetpointSubstep<N> sub{t, h, k, {}};
    for (int s = 0; s < 4; ++s) sub.stage[s] = at(rk4_stage_time(t, h, s));
    table.substeps.push_back(sub);
  });
  return table;
}

//! Setpoints from the exact inverse kinematics of an operational path.
template <class Model, class Path>
SetpointTable<Model::kDof> ik_setpoint_table(const Model& model, const Path& path,
                                             const Vector<double, Model::kDof>& q0,
                                             double duration, double step) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  Vector<double, N> reference = q0;
  SetpointTable<N> table = timed_setpoint_table<N>(path.breakpoints(), duration, step,
                                                   [&](double t) {
                                                     JointSetpoint<N> s =
                                                         ik_setpoint(model, path, t, reference);
                                                     reference = s.q;
                                                     return s;
                                                   });
  table.task_nodes.reserve(table.steps + 1);
  for (int k = 0; k <= table.steps; ++k) table.task_nodes.push_back(path.evaluate(k * step).position);
  return table;
}

}  // namespace robotune
