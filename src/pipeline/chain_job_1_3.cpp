// Instantiations of the main job on a robot file for 1, 2, 3 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"
#include "pipeline/chain_job_counts.hpp"

namespace robotune::pipeline_detail {

#if ROBOTUNE_CHAIN_JOB(1)
template ChainPipelineSummary run_chain_job<1>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<1>(const Problem&, const ChainTuningCostOptions&);
#endif
#if ROBOTUNE_CHAIN_JOB(2)
template ChainPipelineSummary run_chain_job<2>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<2>(const Problem&, const ChainTuningCostOptions&);
#endif
#if ROBOTUNE_CHAIN_JOB(3)
template ChainPipelineSummary run_chain_job<3>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<3>(const Problem&, const ChainTuningCostOptions&);
#endif

}  // namespace robotune::pipeline_detail
