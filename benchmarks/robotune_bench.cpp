// robotune_bench: Google Benchmark suite on the seed problem, with Orocos KDL as the peer
// run side by side on the same chain (rotor inertias and friction set to zero, which KDL
// does not model). See BENCHMARKS.md for how to run it and the figures measured.

#include <cmath>
#include <random>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>
#include <kdl/chaindynparam.hpp>

#include "kdl_peer.hpp"
#include "robotune/identification/identify.hpp"
#include "robotune/identification/joint_log.hpp"
#include "robotune/problem/load_problem.hpp"
#include "robotune/simulation/problem_simulation.hpp"
#include "robotune/tuning/optimizer.hpp"

namespace robotune {
namespace {

using Model = ScaraModel<double>;

// Random states inside the joint limits (fixed seed), cycled through by the loops.
struct States {
  std::vector<Vector<double, 4>> q, qd, tau;
  explicit States(const JointLimits<4>& lim) {
    std::mt19937 rng(42);
    for (int k = 0; k < 256; ++k) {
      Vector<double, 4> a, b, c;
      for (int i = 0; i < 4; ++i) {
        a(i) = std::uniform_real_distribution<double>(lim.lower[i], lim.upper[i])(rng);
        b(i) = std::uniform_real_distribution<double>(-2, 2)(rng);
        c(i) = std::uniform_real_distribution<double>(-20, 20)(rng);
      }
      q.push_back(a);
      qd.push_back(b);
      tau.push_back(c);
    }
  }
};

struct SameChain {
  Problem problem = seed_problem();
  ScaraParameters params = testing::without_rotors(problem.robot.scara);
  Model plant = Model::from_physical(params, problem.plant_payload, problem.robot.limits);
  Model nominal = Model::from_physical(params, 0.0, problem.robot.limits);
  KDL::Chain plant_chain = testing::make_kdl_scara(params, problem.plant_payload);
  KDL::Chain nominal_chain = testing::make_kdl_scara(params, 0.0);
  States states{problem.robot.limits};
};

SameChain& same_chain() {
  static SameChain c;
  return c;
}

void BM_ModelTerms_robotune(benchmark::State& state) {
  SameChain& c = same_chain();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& q = c.states.q[k & 255];
    const auto& qd = c.states.qd[k & 255];
    Matrix<double, 4> B = c.plant.inertia_matrix(q);
    Vector<double, 4> n = c.plant.nonlinear_terms(q, qd);  // C q̇ + g (F = 0 on this chain)
    benchmark::DoNotOptimize(B);
    benchmark::DoNotOptimize(n);
    ++k;
  }
}

void BM_ModelTerms_kdl(benchmark::State& state) {
  SameChain& c = same_chain();
  KDL::ChainDynParam dyn(c.plant_chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray q(4), qd(4), cor(4), grav(4);
  KDL::JntSpaceInertiaMatrix M(4);
  std::size_t k = 0;
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) {
      q(i) = c.states.q[k & 255](i);
      qd(i) = c.states.qd[k & 255](i);
    }
    dyn.JntToMass(q, M);
    dyn.JntToCoriolis(q, qd, cor);
    dyn.JntToGravity(q, grav);
    benchmark::DoNotOptimize(M.data.data());
    benchmark::DoNotOptimize(cor.data.data());
    benchmark::DoNotOptimize(grav.data.data());
    ++k;
  }
}

void BM_ForwardDynamics_robotune(benchmark::State& state) {
  SameChain& c = same_chain();
  std::size_t k = 0;
  for (auto _ : state) {
    Vector<double, 4> qdd =
        c.plant.forward_dynamics(c.states.q[k & 255], c.states.qd[k & 255], c.states.tau[k & 255]);
    benchmark::DoNotOptimize(qdd);
    ++k;
  }
}

void BM_ForwardDynamics_kdl(benchmark::State& state) {
  SameChain& c = same_chain();
  bench::KdlPlant plant(c.plant_chain, c.problem.robot.limits, 9.81);
  std::size_t k = 0;
  for (auto _ : state) {
    Vector<double, 4> qdd =
        plant.forward_dynamics(c.states.q[k & 255], c.states.qd[k & 255], c.states.tau[k & 255]);
    benchmark::DoNotOptimize(qdd);
    ++k;
  }
}

// The seed closed loop: robust control on the nominal model, RK4 at 1 ms over 4 s,
// CLIK setpoints computed once.
SimulationSetup seed_setup() {
  Problem p = seed_problem();
  p.controller.type = ControllerType::kRobust;
  p.controller.model = "nominal";
  return make_simulation_setup(p);
}

// The timed loop shared by the closed-loop benchmarks: one whole run per iteration.
template <class Plant, class Controller, typename Scalar = double>
void time_runs(benchmark::State& state, const Plant& plant, const Controller& ctrl,
               const SimulationSetup& setup) {
  const Vector<Scalar, 4> q0 = setup.q0.template cast<Scalar>();
  const Vector<Scalar, 4> qd0 = setup.qd0.template cast<Scalar>();
  for (auto _ : state) {
    auto r = simulate_rk4<Plant, Controller, Scalar>(plant, ctrl, *setup.setpoints,
                                                     setup.settings, q0, qd0);
    benchmark::DoNotOptimize(r.metrics.cost);
  }
}

void BM_SeedSimulation_robotune(benchmark::State& state) {
  const SimulationSetup setup = seed_setup();
  time_runs(state, setup.plant, RobustController<Model, double>(setup.controller_model, setup.gains),
            setup);
}

// The same loop on the rotor-free chain: robotune and KDL side by side.
void BM_SeedSimulation_robotune_same_chain(benchmark::State& state) {
  const SimulationSetup setup = seed_setup();
  SameChain& c = same_chain();
  time_runs(state, c.plant, RobustController<Model, double>(c.nominal, setup.gains), setup);
}

void BM_SeedSimulation_kdl(benchmark::State& state) {
  const SimulationSetup setup = seed_setup();
  SameChain& c = same_chain();
  const bench::KdlPlant plant(c.plant_chain, c.problem.robot.limits, 9.81);
  const bench::KdlRobustController ctrl(c.nominal_chain, 9.81, setup.gains.kp, setup.gains.kd,
                                        setup.gains.rho, setup.gains.eps);
  time_runs(state, plant, ctrl, setup);
}

// The seed cost and its exact gradient with respect to 10 gains (K_P, K_D per joint, ρ, ε).
void BM_SeedGradient(benchmark::State& state) {
  using Jet = ceres::Jet<double, 10>;
  const SimulationSetup setup = seed_setup();
  ControllerGains<Jet, 4> g;
  for (int i = 0; i < 4; ++i) {
    g.kp(i) = Jet(setup.gains.kp(i), i);
    g.kd(i) = Jet(setup.gains.kd(i), 4 + i);
  }
  g.rho = Jet(setup.gains.rho, 8);
  g.eps = Jet(setup.gains.eps, 9);
  g.p_scale = Jet(1.0);
  time_runs<Model, RobustController<Model, Jet>, Jet>(
      state, setup.plant, RobustController<Model, Jet>(setup.controller_model, g), setup);
}

// Regressor build and QR solve on 4 s of noiseless data (4001 samples).
void BM_Identification(benchmark::State& state) {
  const Problem p = seed_problem();
  IdentificationSection s = p.identification;
  s.noise_q.setZero();
  s.noise_tau.setZero();
  const IdentificationData data = generate_identification_data(p, s, 4.0, 7);
  const Model kin = nominal_model(p);
  EstimationSettings es;
  for (auto _ : state) {
    const EstimationResult r = estimate_least_squares(kin, data, es);
    benchmark::DoNotOptimize(r.pi);
  }
  state.counters["samples"] = static_cast<double>(data.size());
}

// The log cutoff's spectrum (cutoff_from_spectrum) of 7 joints over state.range(0) samples
// at 1 kHz: 100000 = 2^5 5^5 and the prime 100003 take the same time (its FFT is padded to
// 101250 = 2 3^4 5^4; unpadded, kissfft's cost of a prime length is n^2).
void BM_LogCutoff(benchmark::State& state) {
  JointLogSegment seg;
  seg.step = 1e-3;
  const auto n = static_cast<Eigen::Index>(state.range(0));
  seg.q.resize(n, 7);
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index i = 0; i < 7; ++i) seg.q(k, i) = std::sin(0.5 * static_cast<double>(i + 1) * 1e-3 * static_cast<double>(k));
  for (auto _ : state) benchmark::DoNotOptimize(cutoff_from_spectrum(seg));
}

// A whole LN_BOBYQA run on the seed tuning problem (single-threaded objective).
void BM_Tuning(benchmark::State& state) {
  const Problem p = seed_problem();
  TuningObjective objective(p);
  objective.set_threads(1);
  TuningSettings ts;
  ts.max_evaluations = p.tuning.max_evaluations;
  const auto optimizer = make_optimizer("LN_BOBYQA");
  int sims = 0;
  for (auto _ : state) {
    const TuningResult r = optimizer->minimize(objective, ts);
    sims = r.simulations;
    benchmark::DoNotOptimize(r.best_cost);
  }
  state.counters["simulations"] = sims;
}

// One cost evaluation over 64 scenarios (payloads 0–5 kg, mass errors, noise seeds).
void BM_ScenarioCost(benchmark::State& state, int threads) {
  Problem p = seed_problem();
  p.tuning.scenarios.clear();
  for (int s = 0; s < 64; ++s)
    p.tuning.scenarios.push_back({5.0 * (s % 8) / 7.0, 0.95 + 0.1 * (s / 8) / 7.0,
                                  static_cast<unsigned>(100 + s)});
  static TuningObjective* objective = nullptr;
  if (!objective) objective = new TuningObjective(p);  // built once for both variants
  objective->set_threads(threads);
  double cost = 0;
  for (auto _ : state) {
    cost = objective->evaluate_gains(objective->space().baseline()).cost;
    benchmark::DoNotOptimize(cost);
  }
  state.counters["cost"] = cost;
}

// Growth with the horizon: the seed loop over range(0) ms.
void BM_SeedSimulationHorizon(benchmark::State& state) {
  Problem p = seed_problem();
  p.controller.type = ControllerType::kRobust;
  p.simulation.duration = static_cast<double>(state.range(0)) / 1000.0;
  p.trajectory.duration = std::max(p.trajectory.duration, p.simulation.duration);
  const SimulationSetup setup = make_simulation_setup(p);
  time_runs(state, setup.plant, RobustController<Model, double>(setup.controller_model, setup.gains),
            setup);
}

// Growth with the scenario set: one cost evaluation over range(0) scenarios, 2 threads.
void BM_ScenarioCount(benchmark::State& state) {
  Problem p = seed_problem();
  p.tuning.scenarios.clear();
  for (int s = 0; s < state.range(0); ++s)
    p.tuning.scenarios.push_back({5.0 * (s % 8) / 7.0, 1.0, static_cast<unsigned>(100 + s)});
  TuningObjective objective(p);
  objective.set_threads(2);
  for (auto _ : state) benchmark::DoNotOptimize(objective.evaluate_gains(objective.space().baseline()).cost);
}

}  // namespace
}  // namespace robotune

int main(int argc, char** argv) {
  using namespace robotune;
  benchmark::RegisterBenchmark("BM_ModelTerms/robotune", BM_ModelTerms_robotune);
  benchmark::RegisterBenchmark("BM_ModelTerms/kdl", BM_ModelTerms_kdl);
  benchmark::RegisterBenchmark("BM_ForwardDynamics/robotune", BM_ForwardDynamics_robotune);
  benchmark::RegisterBenchmark("BM_ForwardDynamics/kdl", BM_ForwardDynamics_kdl);
  benchmark::RegisterBenchmark("BM_SeedSimulation/robotune", BM_SeedSimulation_robotune)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SeedSimulation/robotune_same_chain",
                               BM_SeedSimulation_robotune_same_chain)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SeedSimulation/kdl", BM_SeedSimulation_kdl)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SeedGradient", BM_SeedGradient)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Identification", BM_Identification)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Tuning", BM_Tuning)->Unit(benchmark::kMillisecond)->Iterations(3);
  benchmark::RegisterBenchmark("BM_LogCutoff", BM_LogCutoff)->Arg(100000)->Arg(100003)->Unit(benchmark::kMillisecond);
  // "Time" is wall-clock time: compare it between the two (CPU is the main thread's).
  benchmark::RegisterBenchmark("BM_ScenarioCost/threads:1", [](benchmark::State& s) { BM_ScenarioCost(s, 1); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ScenarioCost/threads:2", [](benchmark::State& s) { BM_ScenarioCost(s, 2); })
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SeedSimulationHorizon", BM_SeedSimulationHorizon)
      ->Arg(1000)->Arg(2000)->Arg(4000)->Arg(8000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ScenarioCount", BM_ScenarioCount)
      ->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
