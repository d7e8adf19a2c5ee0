// Instantiations of the main job on a robot file for 9 to 12 joints (chain_job.hpp): none in
// the default build; each count that ROBOTUNE_CHAIN_JOINT_COUNTS lists costs about as much
// compile time as chain_job_8.cpp.

#include "pipeline/chain_job.hpp"
#include "pipeline/chain_job_counts.hpp"

namespace robotune::pipeline_detail {

#if ROBOTUNE_CHAIN_JOB(9)
template ChainPipelineSummary run_chain_job<9>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<9>(const Problem&, const ChainTuningCostOptions&);
#endif
#if ROBOTUNE_CHAIN_JOB(10)
template ChainPipelineSummary run_chain_job<10>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<10>(const Problem&, const ChainTuningCostOptions&);
#endif
#if ROBOTUNE_CHAIN_JOB(11)
template ChainPipelineSummary run_chain_job<11>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<11>(const Problem&, const ChainTuningCostOptions&);
#endif
#if ROBOTUNE_CHAIN_JOB(12)
template ChainPipelineSummary run_chain_job<12>(const Problem&, const ChainPipelineIo&);
template std::unique_ptr<ChainTuningCost> make_chain_job_cost<12>(const Problem&, const ChainTuningCostOptions&);
#endif

}  // namespace robotune::pipeline_detail
