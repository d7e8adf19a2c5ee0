// The tuning cost of a robot file's problem and its exact gradient (issue 13 item 11):
// BM_ChainGradient/panda evaluates the cost of problems/panda_redundant.yaml (the robust
// controller on the nominal model, one 4 s closed loop of the 7-joint arm at h = 1 ms with
// RK4) and its gradient in the four default free gains (kp_shared, kd_shared, rho, eps) by
// ceres::Jet<double, 4> through the loop; BM_ChainCost/panda is the same cost without the
// gradient, so that their ratio is the price of the exact gradient. BM_ChainGradient/panda_per_joint
// frees K_P and K_D per joint, rho and eps: 16 gains, four passes of four directions. Plan, CLIK and the
// setpoints are computed once, outside the timed loop (make_chain_tuning_cost).

#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune::bench {
namespace {

Problem panda_problem() { return load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml"); }

const ChainTuningCost& panda_cost() {
  static const std::unique_ptr<ChainTuningCost> cost = make_chain_tuning_cost(panda_problem());
  return *cost;
}

const ChainTuningCost& panda_per_joint_cost() {
  static const std::unique_ptr<ChainTuningCost> cost = [] {
    Problem p = panda_problem();
    p.tuning.free = {{"kp", 10.0, 5000.0, true}, {"kd", 1.0, 500.0, true}, {"rho", 1.0, 1000.0, true},
                     {"eps", 1e-3, 1.0, true}};
    return make_chain_tuning_cost(p);
  }();
  return *cost;
}

void BM_ChainCost_panda(benchmark::State& state) {
  const ChainTuningCost& cost = panda_cost();
  const Eigen::VectorXd x = cost.start();
  for (auto _ : state) benchmark::DoNotOptimize(cost.evaluate(x));
}

void gradient_loop(benchmark::State& state, const ChainTuningCost& cost) {
  const Eigen::VectorXd x = cost.start();
  Eigen::VectorXd g(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.evaluate(x, &g));
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["gains"] = static_cast<double>(x.size());
}

void BM_ChainGradient_panda(benchmark::State& state) { gradient_loop(state, panda_cost()); }
void BM_ChainGradient_panda_per_joint(benchmark::State& state) { gradient_loop(state, panda_per_joint_cost()); }

[[maybe_unused]] const bool kRegistered = [] {
  benchmark::RegisterBenchmark("BM_ChainCost/panda", BM_ChainCost_panda)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainGradient/panda", BM_ChainGradient_panda)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainGradient/panda_per_joint", BM_ChainGradient_panda_per_joint)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace robotune::bench
