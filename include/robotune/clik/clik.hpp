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

#include <Eigen/LU>

#include "robotune/clik/ik_setpoints.hpp"
#include "robotune/error.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/via_point_path.hpp"
#include "robotune/types.hpp"
#include "robotune/model/model.hpp"

namespace robotune {

//! CLIK settings; gains are per operational-space component.
template <int N>
struct ClikSettings {
  enum class Method { kInverse, kTranspose };
  int order = 2;                                      //!< 1 or 2
  Method method = Method::kInverse;                   //!< first order only
  Vector<double, N> gain = Vector<double, N>::Constant(500.0);  //!< K [1/s]
  Vector<double, N> kp = Vector<double, N>::Constant(2500.0);   //!< K_P [1/s²]
  Vector<double, N> kd = Vector<double, N>::Constant(100.0);    //!< K_D [1/s]
  double step = 1e-3;                    //!< RK4 step [s]
  double singularity_threshold = 0.05;   //!< damped least squares below this measure
  double damping = 1e-4;                 //!< largest λ²
};

//! One CLIK sample.
template <int N>
struct ClikSample {
  double t = 0.0;                                  //!< [s]
  Vector<double, N> q, qd, qdd;                    //!< joint position, velocity, acceleration
  Vector<double, N> e, edot;                       //!< operational error and its rate
};

//! A CLIK run.
template <int N>
struct ClikResult {
  std::vector<ClikSample<N>> samples;
  Vector<double, N> max_abs_error = Vector<double, N>::Zero();  //!< max_t |e_i(t)|
  Vector<double, N> min_margin;  //!< smallest distance to a joint limit, per joint
  bool limits_violated = false;  //!< some joint left its limits
  int violation_joint = -1;      //!< first joint to leave its limits (0-based)
  double violation_time = 0.0;   //!< when it did [s]
  int damped_steps = 0;          //!< steps that used the damped least-squares inverse
  bool finite = true;            //!< false if the run produced NaN or Inf

  std::string brief_report() const {
    std::ostringstream s;
    s << "CLIK: " << samples.size() << " samples, max |e| = [" << max_abs_error.transpose()
      << "], min joint-limit margin = [" << min_margin.transpose() << "]";
    if (limits_violated)
      s << ", joint " << violation_joint + 1 << " left its limits at t = " << violation_time
        << " s";
    if (damped_steps > 0) s << ", " << damped_steps << " damped steps";
    if (!finite) s << ", DIVERGED (non-finite state)";
    return s.str();
  }
};

namespace detail {

//! J⁻¹ rhs, or the damped least-squares solution near a singularity.
template <int N>
Vector<double, N> solve_jacobian(const Matrix<double, N, N>& J, const Vector<double, N>& rhs,
                                 double measure, double threshold, double damping,
                                 bool* damped) {
  if (measure >= threshold || threshold <= 0.0) {
    *damped = false;
    return J.partialPivLu().solve(rhs);
  }
  const double r = measure / threshold;
  const double lambda2 = damping * (1.0 - r * r);
  *damped = true;
  const Matrix<double, N, N> JJt =
      J * J.transpose() + lambda2 * Matrix<double, N, N>::Identity();
  return J.transpose() * JJt.partialPivLu().solve(rhs);
}

}  // namespace detail

//! The CLIK law at (t, q, q̇): q̈ (second order) or q̇ (first order); optionally e, ė
//! (second order) and whether the damped inverse was used.
template <class Model, class Path>
Vector<double, Model::kDof> clik_rate(const Model& model, const Path& path,
                                      const ClikSettings<Model::kDof>& settings, double t,
                                      const Vector<double, Model::kDof>& q,
                                      const Vector<double, Model::kDof>& qd,
                                      Vector<double, Model::kDof>* e_out = nullptr,
                                      Vector<double, Model::kDof>* edot_out = nullptr,
                                      bool* damped = nullptr) {
  constexpr int N = Model::kDof;
  static_assert(check_model<Model>(), "see robotune/model/model.hpp");
  using V = Vector<double, N>;
  const PathSample<N> xd = path.evaluate(t);
  const V e = xd.position - model.forward_kinematics(q);
  const Matrix<double, N, N> J = model.analytic_jacobian(q);
  const double m = model.singularity_measure(q);
  bool d = false;
  V out;
  if (settings.order == 2) {
    const V edot = xd.velocity - J * qd;
    const V rhs = xd.acceleration + settings.kd.cwiseProduct(edot) +
                  settings.kp.cwiseProduct(e) - model.jacobian_derivative(q, qd) * qd;
    out = detail::solve_jacobian<N>(J, rhs, m, settings.singularity_threshold,
                                    settings.damping, &d);
    if (edot_out) *edot_out = edot;
  } else if (settings.method == ClikSettings<N>::Method::kInverse) {
    out = detail::solve_jacobian<N>(J, V(xd.velocity + settings.gain.cwiseProduct(e)), m,
                                    settings.singularity_threshold, settings.damping, &d);
  } else {
    out = J.transpose() * settings.gain.cwiseProduct(e);
  }
  if (damped) *damped = d;
  if (e_out) *e_out = e;
  return out;
}

//! The instants an RK4 integrator over [0, steps·h] visits: the grid steps [k h, (k+1) h],
//! each split at the breakpoints inside it. `visit(k, t, dt)` is called for every substep of
//! grid step k in order.
template <class Visit>
void for_each_substep(const std::vector<double>& breakpoints, int steps, double h,
                      Visit&& visit) {
  std::size_t next = 0;
  for (int k = 0; k < steps; ++k) {
    double ta = k * h;
    const double tb = (k + 1) * h;
    while (next < breakpoints.size() && breakpoints[next] <= ta + 1e-9 * h) ++next;
    for (;;) {
      const bool split = next < breakpoints.size() && breakpoints[next] < tb - 1e-9 * h;
      const double te = split ? breakpoints[next] : tb;
      visit(k, ta, te - ta);
      if (!split) break;
      ta = te;
      ++next;
    }
  }
}

//! The time at which RK4 stage s (0..3) of the substep [t, t + h] evaluates the path:
//! t, t + h/2, t + h/2, t + h, moved inside the substep by 1e-9 h at its ends so that a
//! path evaluated there takes the one-sided limit of the piece the substep lies on.
inline double rk4_stage_time(double t, double h, int s) {
  static constexpr double kOffset[4] = {1e-9, 0.5, 0.5, 1.0 - 1e-9};
  return t + kOffset[s] * h;
}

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
