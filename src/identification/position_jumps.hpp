#pragma once
// Internal to the library: the position-jump check of the log readers (the chain's
// load_joint_log and the SCARA's load_data_csv).

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robotune::identification_detail {

//! Throws an Error naming `source`, the row (`rows[k]`, the file's line of sample k) and the
//! column (`names[i]`) when a position q(k, i) leaves the line through its two neighbours
//! (interpolated in time `t`) by more than an arm's motion puts there: an encoder glitch or
//! wrap, or two recordings joined without a time gap; the message ends with `remedy`. Units:
//! m where `prismatic[i]`, else rad. Rows next to a step longer than kGapFactor times the
//! median step are not checked.
void check_position_jumps(const std::string& source, const std::vector<double>& t,
                          const std::vector<std::size_t>& rows, const Eigen::MatrixXd& q,
                          const std::vector<bool>& prismatic, const std::vector<std::string>& names,
                          const std::string& remedy);

}  // namespace robotune::identification_detail
