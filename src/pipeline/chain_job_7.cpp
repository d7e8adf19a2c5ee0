// Instantiations of the main job on a robot file for 7 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"
#include "pipeline/chain_job_counts.hpp"

namespace robotune::pipeline_detail {

#if ROBOTUNE_CHAIN_JOB(7)
template ChainPipelineSummary run_chain_job<7>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<7>(const Problem&, const ChainTuningCostOptions&);
#endif

}  // namespace robotune::pipeline_detail
