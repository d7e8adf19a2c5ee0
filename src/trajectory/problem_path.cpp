#include "robotune/trajectory/problem_path.hpp"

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

}  // namespace

ViaPointPath<4> operational_path(const Problem& problem, const ScaraModel<double>& model) {
  const TrajectorySection& t = problem.trajectory;
  if (t.space != "operational")
    throw Error(problem.source + ": trajectory.space is '" + t.space +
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
    return ViaPointPath<4>(points, times, t.anticipation, t.acceleration_factor, 3);
  } catch (const PathError& e) {
    const int j = e.waypoint();
    const int line = j < static_cast<int>(t.waypoints.size()) ? t.waypoints[j].line : 0;
    throw Error(where(problem, line, j) + ": " + e.what());
  }
}

ViaPointPath<4> joint_path(const Problem& problem) {
  const TrajectorySection& t = problem.trajectory;
  if (t.space != "joint")
    throw Error(problem.source + ": trajectory.space is '" + t.space + "', not a joint path");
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
    return ViaPointPath<4>(t.joint_waypoints, t.joint_times, t.anticipation,
                           t.acceleration_factor);
  } catch (const PathError& e) {
    const int j = e.waypoint();
    const int line = j < static_cast<int>(t.joint_lines.size()) ? t.joint_lines[j] : 0;
    throw Error(where(problem, line, j) + ": " + e.what());
  }
}

}  // namespace robotune
