// Instantiations of the main job on a robot file for 4, 5 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"

namespace robotune::pipeline_detail {

template ChainPipelineSummary run_chain_job<4>(const Problem&, const ChainPipelineIo&);
template ChainPipelineSummary run_chain_job<5>(const Problem&, const ChainPipelineIo&);

}  // namespace robotune::pipeline_detail
