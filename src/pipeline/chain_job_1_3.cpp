// Instantiations of the main job on a robot file for 1, 2, 3 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"

namespace robotune::pipeline_detail {

template ChainPipelineSummary run_chain_job<1>(const Problem&, const ChainPipelineIo&);
template ChainPipelineSummary run_chain_job<2>(const Problem&, const ChainPipelineIo&);
template ChainPipelineSummary run_chain_job<3>(const Problem&, const ChainPipelineIo&);

}  // namespace robotune::pipeline_detail
