// Chain dynamics side by side with Orocos KDL and DART (issue 12, item 8):
//   BM_ChainInverseDynamics/<library>/<robot>, BM_ChainInertiaMatrix/…, BM_ChainForwardDynamics/…
// with <library> in {robotune, kdl, dart} and <robot> in {ur5, panda}. All three read the
// same URDF (robots/ur5.urdf, robots/panda.urdf); motors and friction are off (neither peer
// models them). Each call takes the next state of a ring of 1024 random states drawn
// beforehand, so that no library can reuse a cached result. Before timing, each peer is
// checked against robotune at one state (1e-9 relative to max(1, ‖·‖∞)); a peer that
// computes something else is reported as an error instead of a time.

#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_robots.hpp"
#include "dart_peer.hpp"
#include "robotune/model/serial_chain.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/robot/urdf_loader.hpp"
#include "support/kdl_urdf.hpp"

namespace robotune::bench {
namespace {

constexpr int kRing = 1024;

//! The chain as all three libraries see it: no motors, no friction.
ChainDescription same_chain(const RobotFile& r) {
  ChainDescription d = load_urdf(path_of(r), {r.base, r.tip});
  strip_motors_and_friction(d);
  return d;
}

//! 1024 random states (q within the limits, q̇ and q̈ in [-2, 2], τ in [-20, 20]).
template <int N>
struct StateRing {
  std::vector<Vector<double, N>> q, qd, qdd, tau;
  std::vector<Eigen::VectorXd> qx, qdx, qddx, taux;  // the same, dynamic size (DART)
  std::vector<KDL::JntArray> qk, qdk, qddk, tauk;    // the same, KDL's type
  explicit StateRing(const ChainDescription& d) {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < kRing; ++k) {
      Vector<double, N> a, b, c, t;
      for (int i = 0; i < N; ++i) {
        const JointDescription& j = d.joints[static_cast<std::size_t>(i)];
        const double lo = std::isfinite(j.lower) ? j.lower : -3.0, hi = std::isfinite(j.upper) ? j.upper : 3.0;
        a(i) = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
        b(i) = 2.0 * u(rng);
        c(i) = 2.0 * u(rng);
        t(i) = 20.0 * u(rng);
      }
      q.push_back(a), qd.push_back(b), qdd.push_back(c), tau.push_back(t);
      qx.push_back(a), qdx.push_back(b), qddx.push_back(c), taux.push_back(t);
      KDL::JntArray ka(N), kb(N), kc(N), kt(N);
      ka.data = a, kb.data = b, kc.data = c, kt.data = t;
      qk.push_back(ka), qdk.push_back(kb), qddk.push_back(kc), tauk.push_back(kt);
    }
  }
};

//! kForwardDynamics is `forward_dynamics` (robotune's default); kForwardDynamicsAba and
//! kForwardDynamicsCholesky are its two methods, timed beside it (robotune only).
enum class Algo { kInverseDynamics, kInertiaMatrix, kForwardDynamics, kForwardDynamicsAba, kForwardDynamicsCholesky };

//! ‖a − b‖∞ / max(1, ‖b‖∞).
double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

template <int N>
Eigen::MatrixXd robotune_value(const SerialChain<double, N>& c, const StateRing<N>& s, Algo a, int k) {
  switch (a) {
    case Algo::kInverseDynamics: return c.inverse_dynamics(s.q[k], s.qd[k], s.qdd[k]);
    case Algo::kInertiaMatrix: return c.inertia_matrix(s.q[k]);
    default: return c.forward_dynamics(s.q[k], s.qd[k], s.tau[k]);
  }
}

template <int N>
void run_robotune(benchmark::State& state, const RobotFile& r, Algo a) {
  const ChainDescription d = same_chain(r);
  const SerialChain<double, N> chain(d);
  const StateRing<N> s(d);
  // The two forward-dynamics methods agree (each is checked against KDL in the tests).
  if (a == Algo::kForwardDynamicsAba || a == Algo::kForwardDynamicsCholesky) {
    const Eigen::MatrixXd aba = chain.forward_dynamics_aba(s.q[0], s.qd[0], s.tau[0]);
    if (rel_diff(aba, chain.forward_dynamics_cholesky(s.q[0], s.qd[0], s.tau[0])) > 1e-9) {
      state.SkipWithError("robotune's ABA and Cholesky forward dynamics disagree");
      return;
    }
  }
  int k = 0;
  switch (a) {
    case Algo::kInverseDynamics:
      for (auto _ : state) {
        benchmark::DoNotOptimize(chain.inverse_dynamics(s.q[k], s.qd[k], s.qdd[k]));
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kInertiaMatrix:
      for (auto _ : state) {
        benchmark::DoNotOptimize(chain.inertia_matrix(s.q[k]));
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kForwardDynamics:
      for (auto _ : state) {
        benchmark::DoNotOptimize(chain.forward_dynamics(s.q[k], s.qd[k], s.tau[k]));
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kForwardDynamicsAba:
      for (auto _ : state) {
        benchmark::DoNotOptimize(chain.forward_dynamics_aba(s.q[k], s.qd[k], s.tau[k]));
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kForwardDynamicsCholesky:
      for (auto _ : state) {
        benchmark::DoNotOptimize(chain.forward_dynamics_cholesky(s.q[k], s.qd[k], s.tau[k]));
        k = (k + 1) & (kRing - 1);
      }
      break;
  }
}

template <int N>
void run_kdl(benchmark::State& state, const RobotFile& r, Algo a) {
  const ChainDescription d = same_chain(r);
  const SerialChain<double, N> chain(d);
  const StateRing<N> s(d);
  const KDL::Chain kchain = test::kdl_chain_from_urdf(path_of(r), r.base, r.tip);
  const KDL::Vector g(d.gravity.x(), d.gravity.y(), d.gravity.z());
  KDL::ChainIdSolver_RNE id(kchain, g);
  KDL::ChainFdSolver_RNE fd(kchain, g);
  KDL::ChainDynParam dyn(kchain, g);
  KDL::Wrenches w(kchain.getNrOfSegments(), KDL::Wrench::Zero());
  KDL::JntArray out(N);
  KDL::JntSpaceInertiaMatrix M(N);
  // The peer computes the same thing (checked at state 0).
  Eigen::MatrixXd peer;
  if (a == Algo::kInverseDynamics) id.CartToJnt(s.qk[0], s.qdk[0], s.qddk[0], w, out), peer = out.data;
  if (a == Algo::kInertiaMatrix) dyn.JntToMass(s.qk[0], M), peer = M.data;
  if (a == Algo::kForwardDynamics) fd.CartToJnt(s.qk[0], s.qdk[0], s.tauk[0], w, out), peer = out.data;
  if (rel_diff(peer, robotune_value(chain, s, a, 0)) > 1e-9) {
    state.SkipWithError("KDL disagrees with robotune on this chain");
    return;
  }
  int k = 0;
  switch (a) {
    case Algo::kInverseDynamics:
      for (auto _ : state) {
        id.CartToJnt(s.qk[k], s.qdk[k], s.qddk[k], w, out);
        benchmark::DoNotOptimize(out.data.data());
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kInertiaMatrix:
      for (auto _ : state) {
        dyn.JntToMass(s.qk[k], M);
        benchmark::DoNotOptimize(M.data.data());
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kForwardDynamics:
      for (auto _ : state) {
        fd.CartToJnt(s.qk[k], s.qdk[k], s.tauk[k], w, out);
        benchmark::DoNotOptimize(out.data.data());
        k = (k + 1) & (kRing - 1);
      }
      break;
  }
}

template <int N>
void run_dart(benchmark::State& state, const RobotFile& r, Algo a) {
  const ChainDescription d = same_chain(r);
  const SerialChain<double, N> chain(d);
  const StateRing<N> s(d);
  const dart::dynamics::SkeletonPtr skel = dart_skeleton_from_urdf(path_of(r));
  if (static_cast<int>(skel->getNumDofs()) != N) {
    state.SkipWithError("DART's skeleton has another number of joints");
    return;
  }
  Eigen::MatrixXd peer;
  if (a == Algo::kInverseDynamics) peer = dart_inverse_dynamics(*skel, s.qx[0], s.qdx[0], s.qddx[0]);
  if (a == Algo::kInertiaMatrix) peer = dart_mass_matrix(*skel, s.qx[0]);
  if (a == Algo::kForwardDynamics) peer = dart_forward_dynamics(*skel, s.qx[0], s.qdx[0], s.taux[0]);
  if (rel_diff(peer, robotune_value(chain, s, a, 0)) > 1e-9) {
    state.SkipWithError("DART disagrees with robotune on this chain");
    return;
  }
  int k = 0;
  switch (a) {
    case Algo::kInverseDynamics:
      for (auto _ : state) {
        benchmark::DoNotOptimize(dart_inverse_dynamics(*skel, s.qx[k], s.qdx[k], s.qddx[k]).data());
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kInertiaMatrix:
      for (auto _ : state) {
        benchmark::DoNotOptimize(dart_mass_matrix(*skel, s.qx[k]).data());
        k = (k + 1) & (kRing - 1);
      }
      break;
    case Algo::kForwardDynamics:
      for (auto _ : state) {
        benchmark::DoNotOptimize(dart_forward_dynamics(*skel, s.qx[k], s.qdx[k], s.taux[k]).data());
        k = (k + 1) & (kRing - 1);
      }
      break;
  }
}

template <int N>
void register_robot(const RobotFile& r) {
  const std::pair<const char*, Algo> algos[] = {{"BM_ChainInverseDynamics", Algo::kInverseDynamics},
                                                {"BM_ChainInertiaMatrix", Algo::kInertiaMatrix},
                                                {"BM_ChainForwardDynamics", Algo::kForwardDynamics}};
  for (const auto& [name, a] : algos) {
    const std::string robot = std::string("/") + r.name;
    const Algo algo = a;
    benchmark::RegisterBenchmark((std::string(name) + "/robotune" + robot).c_str(),
                                 [r, algo](benchmark::State& s) { run_robotune<N>(s, r, algo); });
    benchmark::RegisterBenchmark((std::string(name) + "/kdl" + robot).c_str(),
                                 [r, algo](benchmark::State& s) { run_kdl<N>(s, r, algo); });
    benchmark::RegisterBenchmark((std::string(name) + "/dart" + robot).c_str(),
                                 [r, algo](benchmark::State& s) { run_dart<N>(s, r, algo); });
  }
  // The two forward-dynamics methods, each timed (the default above is the faster one).
  const std::string robot = std::string("/") + r.name;
  benchmark::RegisterBenchmark(("BM_ChainForwardDynamics/robotune_aba" + robot).c_str(),
                               [r](benchmark::State& s) { run_robotune<N>(s, r, Algo::kForwardDynamicsAba); });
  benchmark::RegisterBenchmark(("BM_ChainForwardDynamics/robotune_cholesky" + robot).c_str(),
                               [r](benchmark::State& s) { run_robotune<N>(s, r, Algo::kForwardDynamicsCholesky); });
}

//! Registered before main() runs (robotune_bench.cpp's main registers the seed benchmarks).
[[maybe_unused]] const bool kRegistered = [] {
  register_robot<6>(kUr5);
  register_robot<7>(kPanda);
  return true;
}();

}  // namespace
}  // namespace robotune::bench
