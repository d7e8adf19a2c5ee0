#include "identification/position_jumps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/identification/joint_log.hpp"

namespace robotune::identification_detail {
namespace {

// A position off the line through two samples next to it (interpolated between its
// neighbours; at the ends of the log and of its segments, extrapolated from the two on one
// side) by more than any arm's motion puts there: ½ a Δt₁Δt₂ (interpolated) or
// ½ a Δt₁(Δt₁ + Δt₂) (extrapolated) with a = kJumpAcceleration; kJumpNoise times the
// column's noise (the median distance, taken on the distances' own second differences so
// that the motion's curvature is not counted as noise: kCurvatureFree is the ratio of the
// two for white noise on a uniform step); kJumpFloor, and two of the column's encoder
// counts (its least move between rows, when that is common). The noise and floor terms
// scale with the prediction's noise gain √(1 + wa² + wb²), relative to an interpolation on
// a uniform step (√1.5): an extrapolated row's is twice that, one from two rows close in
// time far more. A one-row
// glitch is off by its size and its interpolated neighbours by half of it; a step by half
// of it on the two rows either side. Segments shorter than kLeastSegment rows are not
// checked: which of three rows is off cannot be told.
constexpr double kJumpAcceleration = 1000.0;  // [rad/s² or m/s²]
constexpr double kJumpNoise = 50.0, kJumpFloor = 1e-3;  // [rad or m]
constexpr double kCurvatureFree = 1.71;  // √4.375 / √1.5 (the filters [¼ −1 1.5 −1 ¼] and [−½ 1 −½])
constexpr std::size_t kLeastSegment = 5;
constexpr double kStepMargin = 0.1;
constexpr double kCountShare = 0.01;

// How sample k is predicted: line(k) = wa q(a) + wb q(b), with h the product of the motion
// bound (½ a h), for samples a, b on either side (interpolated) or both on one side.
struct Prediction {
  bool valid = false, interpolated = false;
  std::size_t a = 0, b = 0;
  double wa = 0.0, wb = 0.0, h = 0.0;
};

std::vector<Prediction> predictions(const std::vector<double>& steps, double gap) {
  const std::size_t m = steps.size() + 1;
  const auto ok = [&](std::size_t j) { return j + 1 < m && steps[j] <= gap; };  // step j: rows j, j + 1
  std::vector<std::size_t> segment(m);  // the length of each row's segment
  for (std::size_t from = 0; from < m;) {
    std::size_t to = from;
    while (ok(to)) ++to;
    for (std::size_t k = from; k <= to; ++k) segment[k] = to - from + 1;
    from = to + 1;
  }
  std::vector<Prediction> p(m);
  for (std::size_t k = 0; k < m; ++k) {
    if (segment[k] < kLeastSegment) continue;
    Prediction& f = p[k];
    const bool left = k >= 1 && ok(k - 1), right = ok(k);
    if (left && right) {
      const double h1 = steps[k - 1], h2 = steps[k];
      f = {true, true, k - 1, k + 1, h2 / (h1 + h2), h1 / (h1 + h2), h1 * h2};
    } else if (right && ok(k + 1)) {
      const double h1 = steps[k], h2 = steps[k + 1];
      f = {true, false, k + 1, k + 2, 1.0 + h1 / h2, -h1 / h2, h1 * (h1 + h2)};
    } else if (left && k >= 2 && ok(k - 2)) {
      const double h1 = steps[k - 1], h2 = steps[k - 2];
      f = {true, false, k - 1, k - 2, 1.0 + h1 / h2, -h1 / h2, h1 * (h1 + h2)};
    }
  }
  return p;
}

}  // namespace

void check_position_jumps(const std::string& source, const std::vector<double>& t,
                          const std::vector<std::size_t>& rows, const Eigen::MatrixXd& q,
                          const std::vector<bool>& prismatic, const std::vector<std::string>& names,
                          const std::string& remedy) {
  const std::size_t m = t.size();
  if (m < 4) return;
  std::vector<double> steps(m - 1);
  for (std::size_t k = 0; k + 1 < m; ++k) steps[k] = t[k + 1] - t[k];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double gap = kGapFactor * sorted[sorted.size() / 2];
  const std::vector<Prediction> pred = predictions(steps, gap);
  const auto K = [](std::size_t k) { return static_cast<Eigen::Index>(k); };
  for (Eigen::Index i = 0; i < q.cols(); ++i) {
    // Row k's prediction, and its distance from it, with the positions given by `value`.
    const auto logged = [&](std::size_t j) { return q(K(j), i); };
    const auto line = [&](std::size_t k, const auto& value) {
      const Prediction& f = pred[k];
      return f.wa * value(f.a) + f.wb * value(f.b);
    };
    const auto off_with = [&](std::size_t k, const auto& value) { return std::abs(value(k) - line(k, value)); };
    std::vector<double> off(m, 0.0), signed_off(m, 0.0), second, moves;
    for (std::size_t k = 0; k < m; ++k) {
      if (k + 1 < m && q(K(k + 1), i) != q(K(k), i)) moves.push_back(std::abs(q(K(k + 1), i) - q(K(k), i)));
      if (!pred[k].valid) continue;
      signed_off[k] = q(K(k), i) - line(k, logged);
      off[k] = std::abs(signed_off[k]);
    }
    for (std::size_t k = 1; k + 1 < m; ++k)
      if (pred[k - 1].interpolated && pred[k].interpolated && pred[k + 1].interpolated)
        second.push_back(std::abs(signed_off[k] - 0.5 * (signed_off[k - 1] + signed_off[k + 1])));
    if (second.empty()) continue;
    std::nth_element(second.begin(), second.begin() + static_cast<std::ptrdiff_t>(second.size() / 2), second.end());
    const double noise = second[second.size() / 2] / kCurvatureFree;
    // An encoder count: the least move between rows, when at least kCountShare of the steps
    // (and 3) move by it (to 1.5 times it); a glitch in a still column is not one.
    double count = 0.0;
    if (!moves.empty()) {
      const double least = *std::min_element(moves.begin(), moves.end());
      const auto near = std::count_if(moves.begin(), moves.end(), [&](double v) { return v <= 1.5 * least; });
      if (near >= 3 && static_cast<double>(near) >= kCountShare * static_cast<double>(m - 1)) count = least;
    }
    const double floor = std::max(kJumpFloor, 2.0 * count);
    const auto limit = [&](std::size_t k) {
      const Prediction& f = pred[k];
      const double gain = std::sqrt((1.0 + f.wa * f.wa + f.wb * f.wb) / 1.5);
      return std::max({floor * gain, 0.5 * kJumpAcceleration * f.h, kJumpNoise * noise * gain});
    };
    std::size_t k = 0;
    while (k < m && !(pred[k].valid && off[k] > limit(k))) ++k;
    if (k == m) continue;

    // Which explains row k best: a glitch of one row c (q(c) replaced by its prediction), or
    // a step between rows s and s + 1 (the rows after it moved back by the step's excess
    // over the motion predicted on either side)? The least distance left on the rows around
    // (one window for all); a step only when it leaves kStepMargin of the limit less: at the
    // end of a segment a glitch of the last row and a step before it leave the same, the
    // noise (below a fiftieth of the limit), and a glitch is the likelier.
    const auto left_over = [&](std::size_t from, std::size_t to, const auto& value) {
      double sum = 0.0;
      for (std::size_t j = from; j <= to && j < m; ++j)
        if (pred[j].valid) sum += off_with(j, value);
      return sum;
    };
    const std::size_t lo = k >= 1 ? k - 1 : 0;
    const std::size_t from = k >= 4 ? k - 4 : 0, to = k + 5;  // one window for every candidate
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = k;
    bool glitch = true;
    double size = 0.0;  // the glitch's distance from its prediction, or the step's excess
    for (std::size_t c = lo; c <= k + 2 && c < m; ++c) {
      if (!pred[c].valid) continue;
      const double predicted = line(c, logged);
      const double left = left_over(from, to, [&](std::size_t j) { return j == c ? predicted : logged(j); });
      if (left < best) best = left, at = c, glitch = true, size = std::abs(q(K(c), i) - predicted);
    }
    for (std::size_t s = lo; s <= k + 1 && s + 1 < m; ++s) {
      if (steps[s] > gap) continue;
      // The increment the motion predicts over step s, from the steps before and after it.
      double rate = 0.0;
      int sides = 0;
      if (s >= 1 && steps[s - 1] <= gap) rate += (q(K(s), i) - q(K(s - 1), i)) / steps[s - 1], ++sides;
      if (s + 2 < m && steps[s + 1] <= gap) rate += (q(K(s + 2), i) - q(K(s + 1), i)) / steps[s + 1], ++sides;
      if (sides == 0) continue;
      const double excess = q(K(s + 1), i) - q(K(s), i) - rate / sides * steps[s];
      const double left = left_over(from, to, [&](std::size_t j) { return logged(j) - (j > s ? excess : 0.0); });
      if (left < best - (glitch ? kStepMargin * limit(k) : 0.0)) best = left, at = s, glitch = false, size = std::abs(excess);
    }

    const char* unit = prismatic[static_cast<std::size_t>(i)] ? "m" : "rad";
    std::ostringstream msg;
    msg << source << ":" << rows[at] << ": column '" << names[static_cast<std::size_t>(i)] << "': ";
    if (glitch) {
      const Prediction& f = pred[at];
      msg << "the position " << q(K(at), i) << " " << unit << " is " << size << " " << unit
          << " off the line through rows " << rows[std::min(f.a, f.b)] << " and " << rows[std::max(f.a, f.b)]
          << (f.interpolated ? " around it" : f.a > at ? " after it" : " before it");
    } else {
      msg << "the position jumps from " << q(K(at), i) << " to " << q(K(at + 1), i) << " " << unit << " to row "
          << rows[at + 1] << ", " << size << " " << unit << " beyond the motion around it";
    }
    msg << ": row " << rows[k] << " is " << off[k] << " " << unit << " off its neighbours' line, an acceleration of "
        << 2.0 * off[k] / pred[k].h << " " << unit << "/s^2 (limit: " << kJumpAcceleration << ", and " << kJumpNoise
        << " times the column's noise " << noise << " " << unit << ", at least " << floor << " " << unit
        << (pred[k].interpolated ? "" : ", both times the extrapolation's noise gain")
        << "): a position jump without a time gap (an encoder glitch or wrap, or two recordings joined); " << remedy;
    throw Error(msg.str());
  }
}

}  // namespace robotune::identification_detail
