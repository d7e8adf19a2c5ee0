#include "identification/position_jumps.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/identification/joint_log.hpp"

namespace robotune::identification_detail {
namespace {

// A position off the line through its two neighbours (interpolated in time) by more than
// any arm's motion puts there: ½ a Δt₁Δt₂ with a = kJumpAcceleration, 50 times the joint's
// own 90th percentile of that distance (its noise), and kJumpFloor. A one-row glitch is off
// by its size, a step by half of it; smooth motion by ½ |q̈| Δt₁Δt₂. Rows next to a gap are
// not checked (the gap splits the log).
constexpr double kJumpAcceleration = 1000.0;  // [rad/s² or m/s²]
constexpr double kJumpNoise = 50.0, kJumpFloor = 1e-3;  // [rad or m]

}  // namespace

void check_position_jumps(const std::string& source, const std::vector<double>& t,
                          const std::vector<std::size_t>& rows, const Eigen::MatrixXd& q,
                          const std::vector<bool>& prismatic, const std::vector<std::string>& names,
                          const std::string& remedy) {
  const std::size_t m = t.size();
  if (m < 3) return;
  std::vector<double> steps(m - 1);
  for (std::size_t k = 0; k + 1 < m; ++k) steps[k] = t[k + 1] - t[k];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double gap = kGapFactor * sorted[sorted.size() / 2];
  std::vector<double> off(m, 0.0);
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    std::vector<double> seen;
    for (std::size_t k = 1; k + 1 < m; ++k) {
      const double h1 = steps[k - 1], h2 = steps[k];
      const auto K = static_cast<Eigen::Index>(k);
      const double line = q(K - 1, i) + (q(K + 1, i) - q(K - 1, i)) * h1 / (h1 + h2);
      off[k] = std::abs(q(K, i) - line);
      if (h1 <= gap && h2 <= gap) seen.push_back(off[k]);
    }
    if (seen.empty()) continue;
    const std::size_t at = (seen.size() * 9) / 10;
    std::nth_element(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(at), seen.end());
    const double noise = seen[at];
    const char* unit = prismatic[static_cast<std::size_t>(i)] ? "m" : "rad";
    for (std::size_t k = 1; k + 1 < m; ++k) {
      const double h1 = steps[k - 1], h2 = steps[k];
      if (h1 > gap || h2 > gap) continue;
      const double motion = 0.5 * kJumpAcceleration * h1 * h2;
      if (!(off[k] > std::max({kJumpFloor, motion, kJumpNoise * noise}))) continue;
      // A glitch of one row is off by twice what its neighbours are; a step is off by half
      // its size on the two rows on either side of it.
      const bool glitch = k + 2 < m && off[k + 1] > 1.5 * off[k];
      const std::size_t r = glitch ? k + 1 : k;
      const auto R = static_cast<Eigen::Index>(r);
      std::ostringstream s;
      s << source << ":" << rows[r] << ": column '" << names[static_cast<std::size_t>(i)] << "': ";
      if (glitch)
        s << "the position " << q(R, i) << " " << unit << " is " << off[r] << " " << unit
          << " off the line through rows " << rows[r - 1] << " and " << rows[r + 1] << " around it";
      else
        s << "the position jumps from " << q(R, i) << " to " << q(R + 1, i) << " " << unit << " to row "
          << rows[r + 1] << ", " << 2.0 * off[r] << " " << unit << " beyond the motion around it";
      s << ", an acceleration of " << 2.0 * off[r] / (steps[r - 1] * steps[r]) << " " << unit << "/s^2 (limit: "
        << kJumpAcceleration << ", and " << kJumpNoise << " times the column's own scatter " << noise << " " << unit
        << ", at least " << kJumpFloor << " " << unit
        << "): a position jump without a time gap (an encoder glitch or wrap, or two recordings joined); "
        << remedy;
      throw Error(s.str());
    }
  }
}


}  // namespace robotune::identification_detail
