#pragma once
//! Via-point path with a trapezoidal timing law per segment and anticipated transitions
//! (spec §5), in any space of dimension N (operational [px, py, pz, φ] or joint space):
//!
//!   x(t) = x_0 + Σ_j σ_j(t − t_{j−1} + Δt_j) (x_j − x_{j−1}),
//!
//! where σ_j is the trapezoidal law of segment j normalized to length 1 over
//! T_j = t_j − t_{j−1} with acceleration factor k (a_j = 4 k L_j / T_j², so that
//! s_j = L_j σ_j is the spec's law on the segment's length L_j), σ_j = 0 before its start
//! and 1 after its end. Segment j starts δt_j before segment j−1 ends; the advances
//! accumulate, Δt_j = Δt_{j−1} + δt_j, Δt_1 = 0. Velocity and acceleration are the
//! analytic derivatives of the same sum. The same law applied to each joint with the same
//! T and k gives this straight line in joint space, since σ does not depend on L.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "robotune/error.hpp"
#include "robotune/trajectory/trapezoidal_profile.hpp"
#include "robotune/types.hpp"

namespace robotune {

//! Position, velocity and acceleration of a path at one instant.
template <int N>
struct PathSample {
  Vector<double, N> position = Vector<double, N>::Zero();
  Vector<double, N> velocity = Vector<double, N>::Zero();
  Vector<double, N> acceleration = Vector<double, N>::Zero();
};

//! A path definition that names the waypoint it rejects (0-based index).
class PathError : public Error {
 public:
  PathError(int waypoint, const std::string& message) : Error(message), waypoint_(waypoint) {}
  int waypoint() const { return waypoint_; }

 private:
  int waypoint_;
};

template <int N>
class ViaPointPath {
 public:
  using Point = Vector<double, N>;

  ViaPointPath() = default;

  //! Waypoints x_0..x_M at nominal times t_0..t_M; `anticipation` holds δt of the M−1
  //! transitions (empty: none; one value: every transition); k ≥ 1. Segment lengths L_j
  //! are measured on the first `length_dims` coordinates (all when 0; when those do not
  //! move, on all coordinates). Throws PathError naming the waypoint.
  ViaPointPath(std::vector<Point> points, std::vector<double> times,
               std::vector<double> anticipation, double k, int length_dims = 0)
      : points_(std::move(points)), times_(std::move(times)) {
    const int m = static_cast<int>(points_.size()) - 1;
    if (m < 1) throw PathError(0, "a path needs at least two waypoints");
    if (static_cast<int>(times_.size()) != m + 1)
      throw PathError(0, "one time per waypoint is required");
    for (int j = 0; j <= m; ++j) {
      if (!std::isfinite(times_[j]) || !points_[j].allFinite())
        throw PathError(j, "waypoint " + std::to_string(j) + ": not a finite number");
    }
    for (int j = 1; j <= m; ++j) {
      if (!(times_[j] > times_[j - 1])) {
        std::ostringstream s;
        s << "waypoint " << j << ": time t = " << times_[j]
          << " s must be later than that of waypoint " << j - 1 << " (t = " << times_[j - 1]
          << " s); times must increase";
        throw PathError(j, s.str());
      }
    }
    std::vector<double> delta(static_cast<std::size_t>(m) + 1, 0.0);  // δt_j, j = 2..m
    if (anticipation.size() == 1) {
      for (int j = 2; j <= m; ++j) delta[j] = anticipation[0];
    } else if (!anticipation.empty()) {
      if (static_cast<int>(anticipation.size()) != m - 1) {
        std::ostringstream s;
        s << "anticipation: " << anticipation.size() << " values for " << m - 1
          << " transitions (give one value, or one per transition)";
        throw PathError(0, s.str());
      }
      for (int j = 2; j <= m; ++j) delta[j] = anticipation[j - 2];
    }
    segments_.resize(static_cast<std::size_t>(m));
    double advance = 0.0;  // Δt_j
    for (int j = 1; j <= m; ++j) {
      Segment& seg = segments_[j - 1];
      const double T = times_[j] - times_[j - 1];
      if (j >= 2) {
        const double dt = delta[j];
        if (!(dt >= 0.0) || !(dt < T_of(j - 1))) {
          std::ostringstream s;
          s << "waypoint " << j - 1 << ": anticipation dt = " << dt
            << " s must lie in [0, " << T_of(j - 1) << ") s, the duration of the segment "
            << "that ends there";
          throw PathError(j - 1, s.str());
        }
        advance += dt;
      }
      seg.start = times_[j - 1] - advance;
      seg.end = times_[j] - advance;
      if (j >= 3 && seg.start < segments_[j - 3].end - 1e-12) {
        std::ostringstream s;
        s << "waypoint " << j - 1 << ": anticipation dt = " << delta[j]
          << " s makes segment " << j << " start at " << seg.start
          << " s, before segment " << j - 2 << " has ended (at " << segments_[j - 3].end
          << " s)";
        throw PathError(j - 1, s.str());
      }
      seg.delta = points_[j] - points_[j - 1];
      const int d = length_dims > 0 ? length_dims : N;
      seg.length = seg.delta.head(d).norm();
      if (seg.length == 0.0) seg.length = seg.delta.norm();
      seg.profile = TrapezoidalProfile::from_acceleration_factor(1.0, T, k);
    }
    // Finished segments contribute their whole δ (s = 1): prefix sums in the order the
    // segments are added, so that evaluate() need not walk them.
    reached_.assign(static_cast<std::size_t>(m) + 1, points_.front());
    for (int j = 1; j <= m; ++j) reached_[j] = reached_[j - 1] + 1.0 * segments_[j - 1].delta;
    starts_.resize(static_cast<std::size_t>(m));
    for (int j = 0; j < m; ++j) starts_[j] = segments_[j].start;
  }

  //! x, ẋ, ẍ at time t [s]: the sum over the segments started by t of s_j(t) δ_j. Starts
  //! and ends increase with j and a segment starts only once the one two before it has
  //! ended, so a binary search finds the started ones and at most two are still moving:
  //! O(log m) per call, not O(m).
  PathSample<N> evaluate(double t) const {
    PathSample<N> out;
    // Segments [0, started) have start < t.
    const std::size_t started = static_cast<std::size_t>(
        std::lower_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
    std::size_t first = started;  // segments [0, first) have finished
    while (first > 0) {
      const Segment& seg = segments_[first - 1];
      if (t - seg.start >= seg.profile.duration()) break;
      --first;
    }
    out.position = reached_[first];
    for (std::size_t j = first; j < started; ++j) {
      const Segment& seg = segments_[j];
      const ProfileSample p = seg.profile.evaluate(t - seg.start);
      out.position += p.s * seg.delta;
      out.velocity += p.sd * seg.delta;
      out.acceleration += p.sdd * seg.delta;
    }
    return out;
  }

  //! The time window in which the path passes waypoint j (0-based): from the start of
  //! the segment that ends there to the end of the one that leaves it.
  std::pair<double, double> waypoint_window(int j) const {
    const int m = static_cast<int>(segments_.size());
    const double lo = j >= 1 ? segments_[j - 1].start : -INFINITY;
    const double hi = j < m ? segments_[j].end : INFINITY;
    return {lo, hi};
  }

  //! Travelled length s_j and its rate ṡ_j of segment j (1-based) at time t.
  ProfileSample segment_progress(int j, double t) const {
    const Segment& seg = segments_.at(static_cast<std::size_t>(j - 1));
    ProfileSample p = seg.profile.evaluate(t - seg.start);
    p.s *= seg.length;
    p.sd *= seg.length;
    p.sdd *= seg.length;
    return p;
  }

  //! The times where the acceleration jumps (each segment's start, blend ends and end),
  //! sorted: integrators step onto them to keep their order on this piecewise-smooth path.
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    for (const Segment& seg : segments_) {
      const double tc = seg.profile.blend_time();
      for (double t : {seg.start, seg.start + tc, seg.end - tc, seg.end}) out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  //! When the path reaches its last waypoint [s].
  double arrival_time() const { return segments_.back().end; }
  double start_time() const { return segments_.front().start; }
  int segment_count() const { return static_cast<int>(segments_.size()); }
  double segment_start(int j) const { return segments_.at(j - 1).start; }
  double segment_end(int j) const { return segments_.at(j - 1).end; }
  double segment_length(int j) const { return segments_.at(j - 1).length; }
  //! Segment j's timing law normalized to unit length (σ_j of the header's sum).
  const TrapezoidalProfile& segment_profile(int j) const { return segments_.at(j - 1).profile; }
  const std::vector<Point>& points() const { return points_; }
  const std::vector<double>& times() const { return times_; }

 private:
  struct Segment {
    Point delta = Point::Zero();
    double start = 0.0, end = 0.0, length = 0.0;
    TrapezoidalProfile profile;
  };
  double T_of(int j) const { return times_[j] - times_[j - 1]; }

  std::vector<Point> points_;
  std::vector<double> times_;
  std::vector<Segment> segments_;
  std::vector<Point> reached_;   //!< reached_[j]: the position once segments 1..j are done
  std::vector<double> starts_;   //!< segment start times, increasing
};

//! Distance of the closest approach of the path's first `dims` coordinates to `point`
//! over [t0, t1], and when it happens.
struct ClosestApproach {
  double distance = 0.0;  //!< [m]
  double time = 0.0;      //!< [s]
};

//! Golden-section refinement inside the bracket around the best grid sample.
template <class Dist>
ClosestApproach refine_closest_approach(const Dist& dist, ClosestApproach best, double t0,
                                        double t1, double step) {
  double a = std::max(t0, best.time - step), b = std::min(t1, best.time + step);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  for (int it = 0; it < 80; ++it) {
    if (dist(c) < dist(d)) b = d; else a = c;
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  const double tm = 0.5 * (a + b);
  if (dist(tm) < best.distance) best = {dist(tm), tm};
  return best;
}

template <int N>
ClosestApproach closest_approach(const ViaPointPath<N>& path, const Vector<double, N>& point,
                                 int dims, double t0, double t1, double step) {
  auto dist = [&](double t) {
    return (path.evaluate(t).position - point).head(dims).norm();
  };
  ClosestApproach best{dist(t0), t0};
  const int n = static_cast<int>(std::ceil((t1 - t0) / step));
  for (int i = 1; i <= n; ++i) {
    const double t = std::min(t1, t0 + i * step);
    const double d = dist(t);
    if (d < best.distance) best = {d, t};
  }
  return refine_closest_approach(dist, best, t0, t1, step);
}

//! The closest approach to waypoint `j` of the path, searched on the grid t0 + i·step in
//! the waypoint's window (waypoint_window) only, so that all waypoints together cost
//! O(samples), not O(samples × waypoints).
template <int N>
ClosestApproach closest_approach_to_waypoint(const ViaPointPath<N>& path, int j, int dims,
                                             double t0, double t1, double step) {
  const Vector<double, N>& point = path.points()[static_cast<std::size_t>(j)];
  auto dist = [&](double t) {
    return (path.evaluate(t).position - point).head(dims).norm();
  };
  const auto [lo, hi] = path.waypoint_window(j);
  const int n = static_cast<int>(std::ceil((t1 - t0) / step));
  const int i0 = lo <= t0 ? 0 : std::min(n, static_cast<int>(std::floor((lo - t0) / step)));
  const int i1 = hi >= t1 ? n : std::min(n, static_cast<int>(std::ceil((hi - t0) / step)));
  auto grid = [&](int i) { return i == 0 ? t0 : std::min(t1, t0 + i * step); };
  ClosestApproach best{dist(grid(i0)), grid(i0)};
  for (int i = i0 + 1; i <= i1; ++i) {
    const double t = grid(i);
    const double d = dist(t);
    if (d < best.distance) best = {d, t};
  }
  return refine_closest_approach(dist, best, t0, t1, step);
}

}  // namespace robotune
