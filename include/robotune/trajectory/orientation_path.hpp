#pragma once
//! Orientation along a via-point path with anticipation (`../shared/spec/orientation-path.md`):
//! segment j turns R_{j−1} into R_j = R_{j−1} Exp(θ_j r̂_j) (r̂_j in the frame of waypoint j−1,
//! θ_j ∈ [0, π]) with the position segment's normalized timing law σ_j, and
//!
//!   R_d(t) = R_0 Π_j Exp(σ_j(t) θ_j r̂_j)
//!   ω_d(t) = Σ_j θ_j σ̇_j a_j,                      a_j = P_j r̂_j, P_j = R_0 Π_{i<j} Exp(σ_i θ_i r̂_i)
//!   ω̇_d(t) = Σ_j θ_j [σ̈_j a_j + σ̇_j (ω_{<j} × a_j)], ω_{<j} = Σ_{i<j} θ_i σ̇_i a_i.
//!
//! The timing (segment starts, anticipation, laws) is the position path's, so position and
//! orientation leave and reach each waypoint together.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Core>

#include "robotune/trajectory/rotation.hpp"
#include "robotune/trajectory/via_point_path.hpp"

namespace robotune {

//! Orientation, angular velocity and angular acceleration of a path at one instant, all in
//! the base frame.
struct OrientationSample {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      //!< ω_d [rad/s]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  //!< ω̇_d [rad/s²]
};

class OrientationPath {
 public:
  OrientationPath() = default;

  //! Waypoint orientations R_0..R_M (one per waypoint of `timing`), timed by `timing`'s
  //! segments. A matrix more than 1e-6 from a rotation (max |RᵀR − I|, det R − 1) is a
  //! PathError naming the waypoint; within that it is re-orthonormalized.
  template <int N>
  OrientationPath(const std::vector<Eigen::Matrix3d>& rotations, const ViaPointPath<N>& timing) {
    const int m = timing.segment_count();
    if (static_cast<int>(rotations.size()) != m + 1) {
      std::ostringstream s;
      s << rotations.size() << " orientations for a path of " << m + 1
        << " waypoints (one orientation per waypoint)";
      throw PathError(0, s.str());
    }
    rotations_.reserve(rotations.size());
    for (int j = 0; j <= m; ++j) {
      const Eigen::Matrix3d& R = rotations[static_cast<std::size_t>(j)];
      if (!R.allFinite()) throw PathError(j, "waypoint " + std::to_string(j) + ": the orientation is not finite");
      const double defect = rotation_defect(R);
      if (!(defect <= 1e-6)) {
        std::ostringstream s;
        s << "waypoint " << j << ": the orientation matrix is " << defect
          << " from a rotation (|RᵀR − I| or det R − 1; the limit is 1e-6)";
        throw PathError(j, s.str());
      }
      rotations_.push_back(Eigen::Quaterniond(R).normalized().toRotationMatrix());
    }
    segments_.resize(static_cast<std::size_t>(m));
    reached_.assign(static_cast<std::size_t>(m) + 1, rotations_.front());
    for (int j = 1; j <= m; ++j) {
      Segment& seg = segments_[static_cast<std::size_t>(j - 1)];
      const Eigen::Vector3d phi = rotation_log(Eigen::Matrix3d(rotations_[j - 1].transpose() * rotations_[j]));
      seg.angle = phi.norm();
      seg.axis = seg.angle > 0.0 ? Eigen::Vector3d(phi / seg.angle) : Eigen::Vector3d::UnitZ();
      seg.start = timing.segment_start(j);
      seg.profile = timing.segment_profile(j);
      reached_[j] = reached_[j - 1] * rotation_exp<double>(seg.angle * seg.axis);
      starts_.push_back(seg.start);
    }
  }

  //! R_d, ω_d, ω̇_d at time t [s]. Segments finished by t contribute their whole rotation
  //! (prefix products), unstarted ones nothing, and at most two move at once (the position
  //! path's anticipation rule): O(log M) per call.
  OrientationSample evaluate(double t) const {
    OrientationSample out;
    const std::size_t started = static_cast<std::size_t>(
        std::lower_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
    std::size_t first = started;
    while (first > 0) {
      const Segment& seg = segments_[first - 1];
      if (t - seg.start >= seg.profile.duration()) break;
      --first;
    }
    Eigen::Matrix3d P = reached_[first];  // P_j
    for (std::size_t j = first; j < started; ++j) {
      const Segment& seg = segments_[j];
      const ProfileSample p = seg.profile.evaluate(t - seg.start);
      const Eigen::Vector3d a = P * seg.axis;  // a_j, base frame
      out.angular_acceleration += seg.angle * (p.sdd * a + p.sd * out.angular_velocity.cross(a));
      out.angular_velocity += seg.angle * p.sd * a;
      P = P * rotation_exp<double>(p.s * seg.angle * seg.axis);
    }
    out.rotation = P;
    return out;
  }

  int segment_count() const { return static_cast<int>(segments_.size()); }
  //! θ_j [rad] and r̂_j (frame of waypoint j−1) of segment j (1-based).
  double segment_angle(int j) const { return segments_.at(static_cast<std::size_t>(j - 1)).angle; }
  const Eigen::Vector3d& segment_axis(int j) const { return segments_.at(static_cast<std::size_t>(j - 1)).axis; }
  const std::vector<Eigen::Matrix3d>& rotations() const { return rotations_; }

 private:
  struct Segment {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double angle = 0.0, start = 0.0;
    TrapezoidalProfile profile;
  };
  std::vector<Eigen::Matrix3d> rotations_;
  std::vector<Segment> segments_;
  std::vector<Eigen::Matrix3d> reached_;  //!< reached_[j] = R_0 Exp(θ_1 r̂_1) … Exp(θ_j r̂_j)
  std::vector<double> starts_;
};

}  // namespace robotune
