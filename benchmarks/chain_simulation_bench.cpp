// A whole closed loop on a chain (issue 13, item 11): BM_ChainSimulation/<library>/<robot>,
// <library> in {robotune, kdl}, <robot> in {ur5, panda}. Both simulate 4 s of inverse-dynamics
// control (K_P = 400, K_D = 40 per joint, the controller's model the plant itself) tracking
// q_d(t) = q_0 + a sin(ω t) from an offset start, with RK4 at h = 1 ms (4000 steps, 16000
// controller and forward-dynamics evaluations):
//   robotune: simulate_rk4 on SerialChain<double, N> (plant and controller model), with the
//             metrics and checks it always does at every node (no noise, no saturation);
//   kdl:      the same RK4 written here on KDL's ChainIdSolver_RNE (controller) and
//             ChainFdSolver_RNE (plant), reading the same URDF through kdl_parser.
// Motors and friction are off (KDL does not model them). The setpoints are computed once,
// outside the timed loop, and both loops use the same table. Before timing, the two final
// joint positions are compared (1e-9 rad); a disagreement is reported as an error, not a time.

#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_robots.hpp"
#include "robotune/control/controllers.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "robotune/simulation/setpoint_table.hpp"
#include "robotune/simulation/simulator.hpp"
#include "support/kdl_urdf.hpp"

namespace robotune::bench {
namespace {

constexpr double kDuration = 4.0, kStep = 1e-3, kKp = 400.0, kKd = 40.0;

template <int N>
struct Loop {
  ChainDescription description;
  SerialChain<double, N> chain;
  SetpointTable<N> table;
  Vector<double, N> q0, qd0;

  explicit Loop(const RobotFile& r) : description(load_urdf(path_of(r), {r.base, r.tip})) {
    strip_motors_and_friction(description);
    chain = SerialChain<double, N>(description);
    // q_d(t) = c + a sin(ω_i t) inside each joint's range, ω_i from 1 to 2 rad/s.
    Vector<double, N> c, a, w;
    const auto& lim = chain.joint_limits();
    for (int i = 0; i < N; ++i) {
      const double lo = std::isfinite(lim.lower[i]) ? lim.lower[i] : -3.0;
      const double hi = std::isfinite(lim.upper[i]) ? lim.upper[i] : 3.0;
      c(i) = 0.5 * (lo + hi);
      a(i) = 0.2 * (hi - lo) * 0.5;
      w(i) = 1.0 + static_cast<double>(i) / N;
    }
    table = timed_setpoint_table<N>({}, kDuration, kStep, [&](double t) {
      JointSetpoint<N> s;
      for (int i = 0; i < N; ++i) {
        s.q(i) = c(i) + a(i) * std::sin(w(i) * t);
        s.qd(i) = a(i) * w(i) * std::cos(w(i) * t);
        s.qdd(i) = -a(i) * w(i) * w(i) * std::sin(w(i) * t);
      }
      return s;
    });
    q0 = table.nodes.front().q + Vector<double, N>::Constant(0.02);
    qd0 = Vector<double, N>::Zero();
  }

  SimulationSettings<N> settings() const {
    SimulationSettings<N> s;
    s.saturate = false;  // KDL's loop applies the command as it is
    return s;
  }
};

template <int N>
SimulationResult<double, N> robotune_run(const Loop<N>& loop, bool record_log) {
  ControllerGains<double, N> g;
  g.kp = Vector<double, N>::Constant(kKp);
  g.kd = Vector<double, N>::Constant(kKd);
  const InverseDynamicsController<SerialChain<double, N>, double> controller(loop.chain, g);
  SimulationSettings<N> settings = loop.settings();
  settings.record_log = record_log;
  return simulate_rk4<SerialChain<double, N>>(loop.chain, controller, loop.table, settings, loop.q0, loop.qd0);
}

//! The same RK4 loop on KDL's solvers; returns the final joint positions.
template <int N>
class KdlLoop {
 public:
  explicit KdlLoop(const RobotFile& r, const Loop<N>& loop)
      : loop_(loop),
        chain_(test::kdl_chain_from_urdf(path_of(r), r.base, r.tip)),
        g_(loop.description.gravity.x(), loop.description.gravity.y(), loop.description.gravity.z()),
        id_(chain_, g_),
        fd_(chain_, g_),
        w_(chain_.getNrOfSegments(), KDL::Wrench::Zero()),
        q_(N), qd_(N), qdd_(N), tau_(N) {}

  Vector<double, N> run() {
    Vector<double, N> q = loop_.q0, qd = loop_.qd0;
    static constexpr double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (const SetpointSubstep<N>& sub : loop_.table.substeps) {
      Vector<double, N> kq[4], kv[4];
      for (int s = 0; s < 4; ++s) {
        const Vector<double, N> qs = s == 0 ? q : Vector<double, N>(q + c[s] * sub.h * kq[s - 1]);
        const Vector<double, N> vs = s == 0 ? qd : Vector<double, N>(qd + c[s] * sub.h * kv[s - 1]);
        kq[s] = vs;
        kv[s] = plant(qs, vs, control(sub.stage[s], qs, vs));
      }
      q += sub.h / 6.0 * (kq[0] + 2.0 * kq[1] + 2.0 * kq[2] + kq[3]);
      qd += sub.h / 6.0 * (kv[0] + 2.0 * kv[1] + 2.0 * kv[2] + kv[3]);
    }
    return q;
  }

 private:
  // τ = ID(q, q̇, q̈_d + K_D (q̇_d − q̇) + K_P (q_d − q)).
  const KDL::JntArray& control(const JointSetpoint<N>& sp, const Vector<double, N>& q, const Vector<double, N>& qd) {
    q_.data = q;
    qd_.data = qd;
    qdd_.data = sp.qdd + kKd * (sp.qd - qd) + kKp * (sp.q - q);
    id_.CartToJnt(q_, qd_, qdd_, w_, tau_);
    return tau_;
  }
  Vector<double, N> plant(const Vector<double, N>& q, const Vector<double, N>& qd, const KDL::JntArray& tau) {
    q_.data = q;
    qd_.data = qd;
    fd_.CartToJnt(q_, qd_, tau, w_, qdd_);
    return qdd_.data;
  }

  const Loop<N>& loop_;
  KDL::Chain chain_;
  KDL::Vector g_;
  KDL::ChainIdSolver_RNE id_;
  KDL::ChainFdSolver_RNE fd_;
  KDL::Wrenches w_;
  KDL::JntArray q_, qd_, qdd_, tau_;
};

template <int N>
void run_robotune(benchmark::State& state, const RobotFile& r) {
  const Loop<N> loop(r);
  int steps = 0;
  for (auto _ : state) {
    const SimulationResult<double, N> result = robotune_run(loop, false);
    steps = result.steps;
    benchmark::DoNotOptimize(result.metrics.cost);
  }
  state.counters["steps"] = steps;
}

template <int N>
void run_kdl(benchmark::State& state, const RobotFile& r) {
  const Loop<N> loop(r);
  KdlLoop<N> kdl(r, loop);
  // The two loops end at the same state (the start is 0.02 rad off the path).
  const SimulationResult<double, N> ours = robotune_run(loop, true);
  const Vector<double, N> theirs = kdl.run();
  if (!ours.ok() || ours.log.empty() || (ours.log.back().q - theirs).cwiseAbs().maxCoeff() > 1e-9) {
    state.SkipWithError("KDL's closed loop ends elsewhere than robotune's");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(kdl.run().data());
  state.counters["steps"] = ours.steps;
}

[[maybe_unused]] const bool kRegistered = [] {
  benchmark::RegisterBenchmark("BM_ChainSimulation/robotune/ur5", [](benchmark::State& s) { run_robotune<6>(s, kUr5); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainSimulation/kdl/ur5", [](benchmark::State& s) { run_kdl<6>(s, kUr5); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainSimulation/robotune/panda", [](benchmark::State& s) { run_robotune<7>(s, kPanda); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainSimulation/kdl/panda", [](benchmark::State& s) { run_kdl<7>(s, kPanda); })
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace robotune::bench
