// Instantiations of the main job on a robot file for 7 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"

namespace robotune::pipeline_detail {

template ChainPipelineSummary run_chain_job<7>(const Problem&, const ChainPipelineIo&);

}  // namespace robotune::pipeline_detail
