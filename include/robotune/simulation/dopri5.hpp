#pragma once
//! Adaptive Dormand–Prince 5(4) simulation (Dormand & Prince 1980; Hairer, Nørsett &
//! Wanner, Solving ODEs I, §II.5), the accuracy reference for the fixed-step RK4. The
//! state is augmented with the reference's own state (the CLIK's q_d, q̇_d) so that the
//! setpoints are integrated with the same error control; steps land on every output node
//! and on the path's breakpoints. Error control: max_i |err_i| / (atol + rtol max(|y_i|,
//! |ŷ_i|)) ≤ 1, step factor 0.9 err^(−1/5) clamped to [0.2, 5]. Double precision only.

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "robotune/simulation/simulator.hpp"
#include "robotune/step_count.hpp"

namespace robotune {

//! A setpoint source for the adaptive integrator, possibly with a state of its own.
template <int N>
struct ReferenceOde {
  using State = Vector<double, 2 * N>;
  bool has_state = false;        //!< true: state r = [q_d; q̇_d] is integrated
  State initial = State::Zero();
  //! The setpoint at t (from r when has_state).
  std::function<JointSetpoint<N>(double t, const State& r)> setpoint;
  //! x_d at t, for the operational error.
  std::function<Vector<double, N>(double t)> task;
  std::vector<double> breakpoints;
};

//! The tightest tolerances the adaptive integrator accepts: a local error estimate below
//! about 10³ ε|y| (ε = 2.2·10⁻¹⁶) is round-off, so a tighter tolerance only drives the
//! step to its floor (the review's 1e-300 never finished; 1e-13 takes 0.12 s on the seed).
inline constexpr double kMinDopri5RelTol = 1e-13;
inline constexpr double kMinDopri5AbsTol = 1e-13;

template <class Plant, class Controller>
SimulationResult<double, Plant::kDof> simulate_dopri5(
    const Plant& plant, const Controller& controller, const ReferenceOde<Plant::kDof>& ref,
    const SimulationSettings<Plant::kDof>& settings, double step, double duration,
    const Vector<double, Plant::kDof>& q0, const Vector<double, Plant::kDof>& qd0,
    double rel_tol, double abs_tol) {
  constexpr int N = Plant::kDof;
  using V = Vector<double, N>;
  using Y = Vector<double, 4 * N>;  // [q, q̇, q_d, q̇_d]
  const int steps = step_count(duration, step, "dopri5 simulation");
  rel_tol = std::max(rel_tol, kMinDopri5RelTol);  // problem files reject less (load_problem)
  abs_tol = std::max(abs_tol, kMinDopri5AbsTol);
  SimulationResult<double, N> result;
  RunRecorder<Plant, double, N> recorder(plant, settings, step, steps, result);
  MeasurementNoise<N> noise(settings.noise_q, settings.noise_qd, settings.seed);
  const auto& lim = plant.joint_limits();
  const bool sampled = settings.sample_stride > 0;
  V nq, nqd, tau_hold = V::Zero(), u_hold = V::Zero();

  auto command = [&](const JointSetpoint<N>& sp, const V& q, const V& qd) {
    return controller.torque(sp, V(q + nq), V(qd + nqd));
  };
  auto applied = [&](const V& u) { return settings.saturate ? saturate<double, N>(u, lim) : u; };
  auto control = [&](const JointSetpoint<N>& sp, const V& q, const V& qd) {
    return applied(command(sp, q, qd));
  };
  auto setpoint_of = [&](double t, const Y& y) {
    return ref.setpoint(t, y.template tail<2 * N>());
  };
  auto f = [&](double t, const Y& y) {
    const V q = y.template head<N>(), qd = y.template segment<N>(N);
    const JointSetpoint<N> sp = setpoint_of(t, y);
    const V tau = sampled ? tau_hold : control(sp, q, qd);
    Y dy;
    dy.template head<N>() = qd;
    dy.template segment<N>(N) = plant.forward_dynamics(q, qd, tau);
    if (ref.has_state) {
      dy.template segment<N>(2 * N) = sp.qd;
      dy.template tail<N>() = sp.qdd;
    } else {
      dy.template tail<2 * N>().setZero();
    }
    return dy;
  };

  static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr double a[7][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double b4[7] = {5179.0 / 57600,    0,           7571.0 / 16695, 393.0 / 640,
                                   -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};

  Y y;
  y.template head<N>() = q0;
  y.template segment<N>(N) = qd0;
  y.template tail<2 * N>() = ref.initial;
  noise.draw(nq, nqd);
  {
    const JointSetpoint<N> sp = setpoint_of(0.0, y);
    u_hold = command(sp, y.template head<N>(), y.template segment<N>(N));
    tau_hold = applied(u_hold);
    if (!recorder.record(0, y.template head<N>(), y.template segment<N>(N), sp, ref.task(0.0),
                         tau_hold, u_hold))
      return result;
  }
  double h = step;
  std::size_t next_break = 0;
  for (int k = 0; k < steps; ++k) {
    double t = k * step;
    const double t_end = (k + 1) * step;
    long substeps = 0;
    while (t < t_end - 1e-12 * step) {
      if ((++substeps & 1023) == 0 && stop_requested()) break;  // the recorder reports it
      while (next_break < ref.breakpoints.size() && ref.breakpoints[next_break] <= t + 1e-9 * step)
        ++next_break;
      double stop = t_end;
      if (next_break < ref.breakpoints.size() && ref.breakpoints[next_break] < stop)
        stop = ref.breakpoints[next_break];
      const double hh = std::min(h, stop - t);
      const bool truncated = hh < h;  // shortened to land on a node or a breakpoint
      Y kk[7];
      for (int s = 0; s < 7; ++s) {
        Y ys = y;
        for (int r = 0; r < s; ++r) ys += hh * a[s][r] * kk[r];
        const double off = s == 0 ? 1e-9 : (c[s] == 1.0 ? 1.0 - 1e-9 : c[s]);
        kk[s] = f(t + off * hh, ys);
      }
      // Row 7 of a holds the 5th-order weights (b7 = 0); b4 the embedded 4th order.
      Y y5 = y, err = Y::Zero();
      for (int s = 0; s < 7; ++s) {
        const double b5 = s < 6 ? a[6][s] : 0.0;
        y5 += hh * b5 * kk[s];
        err += hh * (b5 - b4[s]) * kk[s];
      }
      double e = 0.0;
      for (int i = 0; i < 4 * N; ++i) {
        const double sc = abs_tol + rel_tol * std::max(std::abs(y(i)), std::abs(y5(i)));
        e = std::max(e, std::abs(err(i)) / sc);
      }
      if (!std::isfinite(e)) {
        y = y5;  // let the recorder report the non-finite state
        break;
      }
      const bool accepted = e <= 1.0 || hh < 1e-12;
      if (accepted) {
        t += hh;
        y = y5;
      }
      const double factor = e > 0 ? 0.9 * std::pow(e, -0.2) : 5.0;
      const double h_new = std::max(1e-12, hh * std::min(5.0, std::max(0.2, factor)));
      h = (accepted && truncated) ? std::max(h, h_new) : h_new;
    }
    noise.draw(nq, nqd);
    const int node = k + 1;
    const JointSetpoint<N> sp = setpoint_of(node * step, y);
    if (!sampled || node % settings.sample_stride == 0) {
      u_hold = command(sp, y.template head<N>(), y.template segment<N>(N));
      tau_hold = applied(u_hold);
    }
    if (!recorder.record(node, y.template head<N>(), y.template segment<N>(N), sp,
                         ref.task(node * step), tau_hold, u_hold))
      break;
  }
  recorder.finish();
  return result;
}

}  // namespace robotune
