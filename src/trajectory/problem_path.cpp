#include "robotune/trajectory/problem_path.hpp"

#include <algorithm>
#include <sstream>

#include "robotune/error.hpp"
#include "robotune/model/scara_inverse_kinematics.hpp"

namespace robotune {
namespace {

std::string where(const Problem& problem, int line, int index) {
  std::ostringstream s;
  s << problem.source;
  if (line > 0) s << ":" << line;
  s << ": trajectory.waypoints[" << index << "]";
  return s.str();
}

// A path that arrives after trajectory.duration would be cut short without a word.
void check_arrival(const Problem& problem, const ViaPointPath<4>& path, int last_line) {
  const double T = problem.trajectory.duration;
  if (path.arrival_time() <= T + 1e-9 * std::max(1.0, T)) return;
  const int last = static_cast<int>(path.points().size()) - 1;
  std::ostringstream s;
  s << where(problem, last_line, last) << ": the path reaches its last waypoint at t = "
    << path.arrival_time() << " s, after trajectory.duration = " << T
    << " s (it would be cut short); lengthen trajectory.duration or move the waypoint earlier";
  throw Error(s.str());
}

}  // namespace

ViaPointPath<4> operational_path(const Problem& problem, const ScaraModel<double>& model) {
  const TrajectorySection& t = problem.trajectory;
  if (t.space != PathSpace::kOperational)
    throw Error(problem.source + ": trajectory.space is '" + std::string(choice_name(t.space)) +
                "', not an operational-space path");
  std::vector<Vec4> points;
  std::vector<double> times;
  double phi = 0.0;
  for (std::size_t j = 0; j < t.waypoints.size(); ++j) {
    const Waypoint& w = t.waypoints[j];
    if (w.phi) phi = *w.phi;
    const Vec4 x(w.position(0), w.position(1), w.position(2), phi);
    const IkResult ik = inverse_kinematics(model, x);
    if (!ik.ok())
      throw Error(where(problem, w.line, static_cast<int>(j)) + ": p = [" +
                  [&] { std::ostringstream s; s << w.position.transpose(); return s.str(); }() +
                  "] is unreachable: " + ik.message);
    points.push_back(x);
    times.push_back(w.time);
  }
  try {
    ViaPointPath<4> path(points, times, t.anticipation, t.acceleration_factor, 3);
    check_arrival(problem, path, t.waypoints.empty() ? 0 : t.waypoints.back().line);
    return path;
  } catch (const PathError& e) {
    const int j = e.waypoint();
    const int line = j < static_cast<int>(t.waypoints.size()) ? t.waypoints[j].line : 0;
    throw Error(where(problem, line, j) + ": " + e.what());
  }
}

ViaPointPath<4> joint_path(const Problem& problem) {
  const TrajectorySection& t = problem.trajectory;
  if (t.space != PathSpace::kJoint)
    throw Error(problem.source + ": trajectory.space is '" + std::string(choice_name(t.space)) + "', not a joint path");
  const auto& lim = problem.robot.limits;
  for (std::size_t j = 0; j < t.joint_waypoints.size(); ++j) {
    for (int i = 0; i < 4; ++i) {
      if (!lim.contains(i, t.joint_waypoints[j](i), 1e-12)) {
        std::ostringstream s;
        s << where(problem, j < t.joint_lines.size() ? t.joint_lines[j] : 0,
                   static_cast<int>(j))
          << ": q" << i + 1 << " = " << t.joint_waypoints[j](i) << " outside the joint limits ["
          << lim.lower[i] << ", " << lim.upper[i] << "]";
        throw Error(s.str());
      }
    }
  }
  try {
    ViaPointPath<4> path(t.joint_waypoints, t.joint_times, t.anticipation,
                         t.acceleration_factor);
    check_arrival(problem, path, t.joint_lines.empty() ? 0 : t.joint_lines.back());
    return path;
  } catch (const PathError& e) {
    const int j = e.waypoint();
    const int line = j < static_cast<int>(t.joint_lines.size()) ? t.joint_lines[j] : 0;
    throw Error(where(problem, line, j) + ": " + e.what());
  }
}

}  // namespace robotune
