#include "robotune/trajectory/plan.hpp"

#include <cmath>
#include <sstream>

#include "robotune/io/csv.hpp"
#include "robotune/step_count.hpp"
#include "robotune/trajectory/problem_path.hpp"

namespace robotune {

std::string PlanReport::brief_report() const {
  std::ostringstream s;
  s.precision(6);
  s << "plan: " << samples.size() << " samples, arrival at " << arrival_time
    << " s; closest approach to the waypoints [m]:";
  for (const auto& c : closest) s << " " << c.distance;
  return s.str();
}

PlanReport plan_problem(const Problem& problem) {
  const TrajectorySection& tr = problem.trajectory;
  const ScaraModel<double> model = nominal_model(problem);
  const int n = step_count(tr.duration, tr.sample_step, "trajectory.duration / sample_step");
  PlanReport report;
  report.times.reserve(n + 1);
  report.samples.reserve(n + 1);
  if (tr.space == PathSpace::kOperational) {
    const ViaPointPath<4> path = operational_path(problem, model);
    report.arrival_time = path.arrival_time();
    for (int k = 0; k <= n; ++k) {
      const double t = std::min(k * tr.sample_step, tr.duration);
      report.times.push_back(t);
      report.samples.push_back(path.evaluate(t));
    }
    report.waypoints = path.points();
    for (int j = 0; j < static_cast<int>(path.points().size()); ++j)
      report.closest.push_back(
          closest_approach_to_waypoint(path, j, 3, 0.0, tr.duration, tr.sample_step));
  } else {
    // Joint path: x = k(q), ẋ = J q̇, ẍ = J q̈ + J̇ q̇.
    const ViaPointPath<4> path = joint_path(problem);
    report.arrival_time = path.arrival_time();
    auto to_task = [&](const PathSample<4>& qs) {
      PathSample<4> x;
      const Matrix<double, 4> J = model.analytic_jacobian(qs.position);
      x.position = model.forward_kinematics(qs.position);
      x.velocity = J * qs.velocity;
      x.acceleration = J * qs.acceleration +
                       model.jacobian_derivative(qs.position, qs.velocity) * qs.velocity;
      return x;
    };
    for (int k = 0; k <= n; ++k) {
      const double t = std::min(k * tr.sample_step, tr.duration);
      report.times.push_back(t);
      report.samples.push_back(to_task(path.evaluate(t)));
    }
    for (int j = 0; j < static_cast<int>(path.points().size()); ++j) {
      const Vec4 w = model.forward_kinematics(path.points()[j]);
      report.waypoints.push_back(w);
      ClosestApproach best{1e300, 0.0};
      // Only the samples of the waypoint's window: O(samples) for all waypoints together.
      const auto [lo, hi] = path.waypoint_window(j);
      const std::size_t k0 = lo <= 0.0 ? 0 : static_cast<std::size_t>(std::min<double>(
                                                  n, std::floor(lo / tr.sample_step)));
      const std::size_t k1 = hi >= tr.duration ? report.samples.size()
                                               : static_cast<std::size_t>(std::min<double>(
                                                     n, std::ceil(hi / tr.sample_step))) + 1;
      for (std::size_t k = k0; k < k1; ++k) {
        const double d = (report.samples[k].position - w).head<3>().norm();
        if (d < best.distance) best = {d, report.times[k]};
      }
      report.closest.push_back(best);
    }
  }
  return report;
}

void write_plan_csv(const std::string& path, const PlanReport& plan) {
  write_csv(path,
            {"t", "px", "py", "pz", "phi", "vx", "vy", "vz", "vphi", "ax", "ay", "az", "aphi"},
            [&](CsvWriter& w) {
              for (std::size_t k = 0; k < plan.samples.size(); ++k) {
                const auto& s = plan.samples[k];
                w << plan.times[k] << s.position << s.velocity << s.acceleration;
                w.end_row();
              }
            });
}

}  // namespace robotune
