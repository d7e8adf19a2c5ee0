// Instantiations of the main job on a robot file for 6 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"
#include "pipeline/chain_job_counts.hpp"

namespace robotune::pipeline_detail {

#if ROBOTUNE_CHAIN_JOB(6)
template ChainPipelineSummary run_chain_job<6>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<6>(const Problem&, const ChainTuningCostOptions&);
#endif

}  // namespace robotune::pipeline_detail
