// Report captions state what the data of this run show, not the seed's findings: the
// same figure functions, fed data that contradict the seed's story, must say so.

#include <unistd.h>

#include <gtest/gtest.h>

#include "robotune/problem/load_problem.hpp"
#include "robotune/report/figures.hpp"

namespace robotune {
namespace {

std::string temp_dir(const std::string& name) {
  return ::testing::TempDir() + "robotune_captions_" + name + "_" + std::to_string(::getpid());
}

const Figure& named(const std::vector<Figure>& figs, const std::string& name) {
  for (const Figure& f : figs)
    if (f.name == name) return f;
  throw std::runtime_error("no figure " + name);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReportCaptions, ControlCaptionNamesTheJointWhereThisRunsErrorIsLargest) {
  SeedCase a{"case_a", {}}, b{"case_b", {}};
  a.result.metrics.max_abs_joint_error = Vector<double, 4>(0.0, 0.02, 0.001, 0.0);  // joint 2
  b.result.metrics.max_abs_joint_error = Vector<double, 4>(0.5, 0.0, 0.0, 0.0);     // joint 1
  a.result.metrics.saturation_time = 0.25;
  for (SeedCase* c : {&a, &b})
    for (double t : {0.0, 1.0}) {
      LogRow<4> row;
      row.t = t;
      row.q_d = row.q = row.qd = row.e = row.ed = row.tau = row.x_d = row.x = Vector<double, 4>::Zero();
      c->result.log.push_back(row);
    }
  const std::vector<Figure> figs = plot_control(temp_dir("control"), {a, b});
  const std::string& errors = named(figs, "control_position_errors").caption;
  EXPECT_TRUE(has(errors, "case_a 0.02 (joint 2)")) << errors;
  EXPECT_TRUE(has(errors, "case_b 0.5 (joint 1)")) << errors;
  EXPECT_FALSE(has(errors, "joint 3")) << errors;  // the seed's story, false here
  const std::string& torques = named(figs, "control_torques").caption;
  EXPECT_TRUE(has(torques, "case_a 0.25 s")) << torques;
  EXPECT_TRUE(has(torques, "case_b 0 s")) << torques;
}

TEST(ReportCaptions, PathCaptionSaysWhetherThePathPassesThroughItsWaypoints) {
  Problem p = seed_problem();
  const std::string near = named(plot_plan(temp_dir("near"), plan_problem(p)), "path_3d").caption;
  EXPECT_TRUE(has(near, "near, not through")) << near;
  EXPECT_TRUE(has(near, "0.0177")) << near;  // the seed's closest approach to p1 [m]
  p.trajectory.anticipation = {0.0};  // stop at every via point
  const std::string through = named(plot_plan(temp_dir("through"), plan_problem(p)), "path_3d").caption;
  EXPECT_TRUE(has(through, "passes through every intermediate waypoint")) << through;
}

}  // namespace
}  // namespace robotune
