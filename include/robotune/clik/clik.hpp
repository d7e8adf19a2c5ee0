#pragma once
//! Closed-loop inverse kinematics (spec §6), for any model with the robotune model
//! interface (forward_kinematics, analytic_jacobian, jacobian_derivative,
//! singularity_measure, joint_limits). With e = x_d − k(q) and ė = ẋ_d − J_A q̇:
//!
//!   first order, Jacobian inverse:   q̇ = J_A⁻¹ (ẋ_d + K e)
//!   first order, Jacobian transpose: q̇ = J_Aᵀ K e
//!   second order:                    q̈ = J_A⁻¹ (ẍ_d + K_D ė + K_P e − J̇_A q̇)
//!
//! Integration: classical fixed-step RK4 on the state q (first order) or (q, q̇) (second
//! order), with the path evaluated analytically at every stage; a step that straddles one
//! of the path's breakpoints (where ẍ_d jumps) is split there, which keeps fourth order. Near a singularity
//! (singularity_measure below the threshold) J_A⁻¹ becomes the damped least-squares
//! inverse J_Aᵀ (J_A J_Aᵀ + λ² I)⁻¹ with λ² = damping · (1 − (m / threshold)²).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "robotune/clik/clik_law.hpp"
#include "robotune/clik/clik_settings.hpp"
#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/clik/substep_grid.hpp"
#include "robotune/error.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"
#include "robotune/model/model.hpp"

namespace robotune {

//! Integrates the CLIK from q0 (at rest) along `path` over [0, duration] with RK4 at
//! settings.step, substeps split at the path's breakpoints. Calls
//! `on_node(k, sample)` at every grid node k·step, and `on_substep(t, h, stages)` with the
//! joint state and its rate at the four RK4 stages of every substep (the setpoints a
//! controller integrated on the same substeps needs).
template <class Model, class Path, class OnNode, class OnSubstep>
void integrate_clik(const Model& model, const Path& path,
                    const ClikSettings<Model::kDof>& settings,
                    const Vector<double, Model::kDof>& q0, double duration, OnNode&& on_node,
                    OnSubstep&& on_substep) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  static_assert(Model::kTaskDim == N, "CLIK needs a square Jacobian");
  using V = Vector<double, N>;
  using M = Matrix<double, N, N>;
  if (settings.order != 1 && settings.order != 2)
    throw Error("clik: order must be 1 or 2, got " + std::to_string(settings.order));
  if (!(settings.step > 0.0)) throw Error("clik: step must be > 0");
  const double h = settings.step;
  const int steps = step_count(duration, h, "clik");
  bool damped = false;

  auto rate = [&](double t, const V& q, const V& qd, V* e_out, V* edot_out) -> V {
    bool d = false;
    const V out = clik_rate(model, path, settings, t, q, qd, e_out, edot_out, &d);
    damped = damped || d;
    return out;
  };

  // The sample at a node: e, ė, and q̈ (for first order, the derivative of its law).
  auto node_sample = [&](int k, const V& q, const V& qd_in) {
    const double t = k * h;
    ClikSample<N> s;
    s.t = t;
    s.q = q;
    if (settings.order == 2) {
      s.qd = qd_in;
      s.qdd = rate(t, q, qd_in, &s.e, &s.edot);
      return s;
    }
    s.qd = rate(t, q, qd_in, &s.e, nullptr);
    const PathSample<N> xd = path.evaluate(t);
    const M J = model.analytic_jacobian(q);
    const M Jd = model.jacobian_derivative(q, s.qd);
    s.edot = xd.velocity - J * s.qd;
    if (settings.method == ClikSettings<N>::Method::kInverse) {
      bool d = false;
      s.qdd = detail::solve_jacobian<N>(
          J, V(xd.acceleration + settings.gain.cwiseProduct(s.edot) - Jd * s.qd),
          model.singularity_measure(q), settings.singularity_threshold, settings.damping, &d);
    } else {
      s.qdd = Jd.transpose() * settings.gain.cwiseProduct(s.e) +
              J.transpose() * settings.gain.cwiseProduct(s.edot);
    }
    return s;
  };

  V q = q0, qd = V::Zero();
  int node = 0;
  damped = false;
  {
    const ClikSample<N> first = node_sample(0, q, qd);  // sets `damped`: evaluate it first
    if (!on_node(0, first, damped)) return;
  }
  std::array<JointSetpoint<N>, 4> stages;
  bool damped_step = false;
  for_each_substep(path.breakpoints(), steps, h, [&](int k, double t, double dt) {
    if (node < 0) return;  // stopped
    damped = false;
    if (settings.order == 2) {
      // Stage s: state (q_s, v_s) and its acceleration a_s; q_{s+1} = q + c_s dt v_s, ….
      static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
      V qs = q, vs = qd;
      V dq = V::Zero(), dv = V::Zero();
      for (int s = 0; s < 4; ++s) {
        if (s > 0) {
          qs = q + c[s] * dt * stages[s - 1].qd;
          vs = qd + c[s] * dt * stages[s - 1].qdd;
        }
        stages[s].q = qs;
        stages[s].qd = vs;
        stages[s].qdd = rate(rk4_stage_time(t, dt, s), qs, vs, nullptr, nullptr);
        const double w = (s == 0 || s == 3) ? 1.0 : 2.0;
        dq += w * stages[s].qd;
        dv += w * stages[s].qdd;
      }
      q += dt / 6.0 * dq;
      qd += dt / 6.0 * dv;
    } else {
      static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
      V dq = V::Zero();
      for (int s = 0; s < 4; ++s) {
        const V qs = s == 0 ? q : V(q + c[s] * dt * stages[s - 1].qd);
        stages[s].q = qs;
        stages[s].qd = rate(rk4_stage_time(t, dt, s), qs, qd, nullptr, nullptr);
        stages[s].qdd = V::Zero();
        dq += ((s == 0 || s == 3) ? 1.0 : 2.0) * stages[s].qd;
      }
      q += dt / 6.0 * dq;
    }
    damped_step = damped_step || damped;
    on_substep(t, dt, stages);
    if (t + dt >= (k + 1) * h - 1e-9 * h) {  // the substep that closes grid step k
      const bool finite = q.allFinite() && qd.allFinite();
      ClikSample<N> sample;
      if (finite) {
        sample = node_sample(k + 1, q, qd);  // before reading `damped`
      } else {  // on_node sees the non-finite state, so that a run reports its divergence
        sample.t = (k + 1) * h;
        sample.q = q;
        sample.qd = qd;
        sample.qdd = V::Constant(std::numeric_limits<double>::quiet_NaN());
      }
      damped = damped_step;
      damped_step = false;
      node = on_node(k + 1, sample, damped) && finite ? k + 1 : -1;
    }
  });
}

//! Runs the CLIK from q0 (at rest) along `path` over [0, duration], storing a sample
//! every `output_step` (a whole multiple of settings.step).
template <class Model, class Path>
ClikResult<Model::kDof> run_clik(const Model& model, const Path& path,
                                 const ClikSettings<Model::kDof>& settings,
                                 const Vector<double, Model::kDof>& q0, double duration,
                                 double output_step) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  using V = Vector<double, N>;
  const double ratio = output_step / settings.step;
  const int stride = step_count(output_step, settings.step, "clik output step");
  if (stride < 1 || std::abs(ratio - stride) > 1e-9)
    throw Error("clik: the output step must be a whole multiple of the CLIK step");
  ClikResult<N> result;
  result.min_margin = V::Constant(std::numeric_limits<double>::infinity());
  result.samples.reserve(static_cast<std::size_t>(duration / output_step + 2));
  const auto& limits = model.joint_limits();
  auto on_node = [&](int k, const ClikSample<N>& s, bool damped) {
    if (!s.q.allFinite() || !s.qd.allFinite() || !s.qdd.allFinite()) {
      result.finite = false;
      return false;
    }
    if (damped) ++result.damped_steps;
    for (int i = 0; i < N; ++i) {
      result.max_abs_error(i) = std::max(result.max_abs_error(i), std::abs(s.e(i)));
      const double margin = limits.margin(i, s.q(i));
      result.min_margin(i) = std::min(result.min_margin(i), margin);
      if (margin < -1e-9 && !result.limits_violated) {
        result.limits_violated = true;
        result.violation_joint = i;
        result.violation_time = s.t;
      }
    }
    if (k % stride == 0) result.samples.push_back(s);
    return true;
  };
  integrate_clik(model, path, settings, q0, duration, on_node,
                 [](double, double, const std::array<JointSetpoint<N>, 4>&) {});
  return result;
}

}  // namespace robotune
