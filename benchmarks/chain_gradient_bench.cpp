// The tuning cost of a robot file's problem and its exact gradient (issue 13 item 11):
// BM_ChainGradient/panda evaluates the cost of problems/panda_redundant.yaml (the robust
// controller on the nominal model, one 4 s closed loop of the 7-joint arm at h = 1 ms with
// RK4) and its gradient in the four default free gains (kp_shared, kd_shared, rho, eps) by
// ceres::Jet<double, 4> through the loop (4 directions for up to four free gains); BM_ChainCost/panda is the same cost without the
// gradient, so that their ratio is the price of the exact gradient. Plan, CLIK and the
// setpoints are computed once, outside the timed loop (make_chain_tuning_cost).

#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/load_problem.hpp"

namespace robotune::bench {
namespace {

const ChainTuningCost& panda_cost() {
  static const std::unique_ptr<ChainTuningCost> cost =
      make_chain_tuning_cost(load_problem(std::string(ROBOTUNE_SOURCE_DIR) + "/problems/panda_redundant.yaml"));
  return *cost;
}

void BM_ChainCost_panda(benchmark::State& state) {
  const ChainTuningCost& cost = panda_cost();
  const Eigen::VectorXd x = cost.start();
  for (auto _ : state) benchmark::DoNotOptimize(cost.evaluate(x));
}

void BM_ChainGradient_panda(benchmark::State& state) {
  const ChainTuningCost& cost = panda_cost();
  const Eigen::VectorXd x = cost.start();
  Eigen::VectorXd g(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost.evaluate(x, &g));
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["gains"] = static_cast<double>(x.size());
}

[[maybe_unused]] const bool kRegistered = [] {
  benchmark::RegisterBenchmark("BM_ChainCost/panda", BM_ChainCost_panda)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ChainGradient/panda", BM_ChainGradient_panda)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace robotune::bench
