// Instantiations of the main job on a robot file for 6 joints (chain_job.hpp).

#include "pipeline/chain_job.hpp"

namespace robotune::pipeline_detail {

template ChainPipelineSummary run_chain_job<6>(const Problem&, const ChainPipelineIo&);

}  // namespace robotune::pipeline_detail
