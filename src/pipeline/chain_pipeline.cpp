// The main job on a robot file (see chain_pipeline.hpp): the dispatch on the joint count and
// the summary's text. The stages are in chain_job.hpp, instantiated in chain_job_*.cpp.

#include "robotune/pipeline/chain_pipeline.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <type_traits>

#include "pipeline/chain_job.hpp"
#include "pipeline/chain_job_counts.hpp"

namespace robotune {
namespace {

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(4);
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

std::string joined(const std::vector<int>& counts, const char* separator) {
  std::string out;
  for (int c : counts) out += (out.empty() ? "" : separator) + std::to_string(c);
  return out;
}

// This build's joint counts, ascending: "1, 2, 3".
std::string counts_text(const char* separator) { return joined(chain_pipeline_joint_counts(), separator); }

// This build's joint counts with n added, as CMake's list: "1;2;3;4;5;6;7;8;9".
std::string counts_with(int n) {
  std::vector<int> counts = chain_pipeline_joint_counts();
  if (std::find(counts.begin(), counts.end(), n) == counts.end()) counts.push_back(n);
  std::sort(counts.begin(), counts.end());
  return joined(counts, ";");
}

// f(std::integral_constant<int, n>{}) for the problem's joint count n, among those this build
// instantiates (chain_job_counts.hpp); Error for the others.
template <class R, class F>
R with_joint_count(const Problem& problem, F&& f) {
  const int n = static_cast<int>(problem.robot.file->chain.joints.size());
  switch (n) {
#if ROBOTUNE_CHAIN_JOB(1)
    case 1: return f(std::integral_constant<int, 1>{});
#endif
#if ROBOTUNE_CHAIN_JOB(2)
    case 2: return f(std::integral_constant<int, 2>{});
#endif
#if ROBOTUNE_CHAIN_JOB(3)
    case 3: return f(std::integral_constant<int, 3>{});
#endif
#if ROBOTUNE_CHAIN_JOB(4)
    case 4: return f(std::integral_constant<int, 4>{});
#endif
#if ROBOTUNE_CHAIN_JOB(5)
    case 5: return f(std::integral_constant<int, 5>{});
#endif
#if ROBOTUNE_CHAIN_JOB(6)
    case 6: return f(std::integral_constant<int, 6>{});
#endif
#if ROBOTUNE_CHAIN_JOB(7)
    case 7: return f(std::integral_constant<int, 7>{});
#endif
#if ROBOTUNE_CHAIN_JOB(8)
    case 8: return f(std::integral_constant<int, 8>{});
#endif
#if ROBOTUNE_CHAIN_JOB(9)
    case 9: return f(std::integral_constant<int, 9>{});
#endif
#if ROBOTUNE_CHAIN_JOB(10)
    case 10: return f(std::integral_constant<int, 10>{});
#endif
#if ROBOTUNE_CHAIN_JOB(11)
    case 11: return f(std::integral_constant<int, 11>{});
#endif
#if ROBOTUNE_CHAIN_JOB(12)
    case 12: return f(std::integral_constant<int, 12>{});
#endif
    default: {
      const std::string robot = problem.robot.file->origin + ":" + std::to_string(problem.robot.file->line) +
                                ": robot.file " + problem.robot.file->path + " has " + std::to_string(n) +
                                " moving joints; ";
      if (n >= 1 && n <= kMaxChainJobJoints)
        throw Error(robot + "this robotune was built with the pipeline for " + counts_text(", ") +
                    " joints: configure it with -DROBOTUNE_CHAIN_JOINT_COUNTS=\"" + counts_with(n) +
                    "\" and build again (each count adds about four CPU minutes of compilation)");
      throw Error(robot + "the pipeline takes 1 to " + std::to_string(kMaxChainJobJoints) +
                  " joints (fixed-size storage per time step, compiled per joint count)");
    }
  }
}

void check_chain_problem(const Problem& problem, const char* what) {
  if (!problem.robot.file) throw Error(problem.source + ": " + what + " needs a problem whose robot is a file");
  const bool joint = problem.trajectory.space == PathSpace::kJoint;
  if ((joint ? problem.chain.joint_waypoints.size() : problem.chain.waypoints.size()) < 2)
    throw Error(problem.source + ": trajectory.waypoints: a problem whose robot is a file writes its own " +
                (joint ? "joint-space" : "operational") + " waypoints (at least two; see problems/ur5_pick_place.yaml)");
  const int rows = task_rows(problem.chain.task), n = static_cast<int>(problem.robot.file->chain.joints.size());
  if (!joint && rows > n)  // the task is the default (load_problem refuses one a file writes)
    throw Error(problem.robot.file->origin + ":" + std::to_string(problem.robot.file->line) + ": robot.file " +
                problem.robot.file->path + " has " + std::to_string(n) + " moving joints, fewer than the " +
                std::to_string(rows) + " rows of the " + task_kind_name(problem.chain.task) +
                " task (trajectory.task, not written: the default): write trajectory.task: position (3 rows) or "
                "position_yaw (4), or a joint-space path (trajectory.space: joint)");
}

}  // namespace

JointLog load_problem_log(const Problem& problem, const std::string& path, JointLogFormat format) {
  if (!problem.robot.file) throw Error(problem.source + ": a joint log is read for a robot file's problem (robot.file)");
  const ChainDescription& d = problem.robot.file->chain;
  const int n = static_cast<int>(d.joints.size());
  std::vector<bool> prismatic;
  format.gear_ratios.clear();
  format.torque_constants.clear();
  for (int i = 0; i < n; ++i) {
    const JointDescription& j = d.joints[static_cast<std::size_t>(i)];
    prismatic.push_back(j.type == JointType::kPrismatic);
    format.gear_ratios.push_back(j.motor.gear_ratio);
    const bool bounded = j.type != JointType::kContinuous;  // as SerialChain's limits
    format.lower.push_back(bounded ? j.lower : -std::numeric_limits<double>::infinity());
    format.upper.push_back(bounded ? j.upper : std::numeric_limits<double>::infinity());
    format.effort.push_back(j.effort_limit);
  }
  const Eigen::VectorXd& kt = problem.chain.id_torque_constants;
  if (format.currents && kt.size() != n)
    throw Error(problem.source + ": --units tau=A (motor currents) needs identification.torque_constants, one value "
                                 "per joint [N m/A at the motor], in the problem file");
  for (Eigen::Index i = 0; i < kt.size(); ++i) format.torque_constants.push_back(kt(i));
  return load_joint_log(path, prismatic, format);
}

std::vector<int> chain_pipeline_joint_counts() {
  const bool built[kMaxChainJobJoints] = {
      ROBOTUNE_CHAIN_JOB(1), ROBOTUNE_CHAIN_JOB(2),  ROBOTUNE_CHAIN_JOB(3),  ROBOTUNE_CHAIN_JOB(4),
      ROBOTUNE_CHAIN_JOB(5), ROBOTUNE_CHAIN_JOB(6),  ROBOTUNE_CHAIN_JOB(7),  ROBOTUNE_CHAIN_JOB(8),
      ROBOTUNE_CHAIN_JOB(9), ROBOTUNE_CHAIN_JOB(10), ROBOTUNE_CHAIN_JOB(11), ROBOTUNE_CHAIN_JOB(12)};
  std::vector<int> counts;
  for (int n = 1; n <= kMaxChainJobJoints; ++n)
    if (built[n - 1]) counts.push_back(n);
  return counts;
}

ChainPipelineSummary run_chain_pipeline(const Problem& problem, const ChainPipelineIo& io) {
  check_chain_problem(problem, "run_chain_pipeline");
  return with_joint_count<ChainPipelineSummary>(problem, [&](auto n) -> ChainPipelineSummary {
    return pipeline_detail::run_chain_job<decltype(n)::value>(problem, io);
  });
}

std::vector<double> ChainTuningCost::evaluate_batch(const std::vector<Eigen::VectorXd>& points) const {
  std::vector<double> out;
  out.reserve(points.size());
  for (const Eigen::VectorXd& x : points) out.push_back(evaluate(x));
  return out;
}

std::vector<ScenarioTerm> ChainTuningCost::scenario_terms(const Eigen::VectorXd&, const std::vector<int>&, bool) const {
  throw Error("this tuning cost does not split into scenario terms (ChainTuningCost::scenario_terms)");
}

void ChainTuningCost::set_scenario_distributor(ScenarioDistributor distributor) {
  if (!distributor) return;
  throw Error("this tuning cost does not distribute its scenarios (ChainTuningCost::set_scenario_distributor)");
}

std::unique_ptr<ChainTuningCost> make_chain_tuning_cost(const Problem& problem, const ChainTuningCostOptions& options) {
  check_chain_problem(problem, "make_chain_tuning_cost");
  return with_joint_count<std::unique_ptr<ChainTuningCost>>(problem, [&](auto n) -> std::unique_ptr<ChainTuningCost> {
    return pipeline_detail::make_chain_job_cost<decltype(n)::value>(problem, options);
  });
}

std::string ChainPipelineSummary::brief_report() const {
  std::ostringstream s;
  s.precision(4);
  s << "  robot     " << robot << " (" << dof << " joints), " << (space == PathSpace::kJoint ? std::string("joint-space path") : task_kind_name(task) + std::string(" task"))
    << "\n";
  if (controller_model != "nominal" || setpoints == SetpointSource::kIk)
    s << "  control   controller model " << controller_model << ", setpoints from " << choice_name(setpoints) << "\n";
  s << "  plan      arrival at " << arrival_time << " s";
  if (!closest_approach.empty()) s << ", closest approach to the waypoints [" << list(closest_approach) << "] m";
  s << "\n";
  if (has_clik && clik_samples > 0) {
    s << "  clik      max |e_p| = " << clik_max_position_error << " m, max |e_o| = " << clik_max_orientation_error
      << " rad, min joint-limit margin " << min_joint_limit_margin;
    if (null_space)
      s << " (" << min_joint_limit_margin_without_null_space << " without the null-space motion, redundancy "
        << redundancy << ")";
    s << (limits_violated ? ", JOINT LIMITS VIOLATED" : ", within the joint limits") << "\n";
  }
  for (const ChainCaseSummary& c : cases) {
    s << "  simulate  " << c.name << std::string(c.name.size() < 26 ? 26 - c.name.size() : 1, ' ') << "max |q~| = ["
      << list(c.max_abs_joint_error) << "], cost " << c.cost;
    if (has_clik) s << ", max |e_p| " << c.max_position_error << " m";
    if (c.status != "ok") s << " (" << c.status << ": " << c.message << ")";
    s << "\n";
  }
  if (id_samples > 0) {
    // A log has no truth to compare with: its line says where the data came from instead.
    s << "  identify  " << id_samples << " samples, " << id_base_parameters << " base parameters, ";
    if (id_from_log) s << "from a log";
    else s << "relative error <= " << id_max_relative_error << " on the well-excited ones";
    s << " (poorly excited: " << (id_poorly_excited.empty() ? std::string("none") : std::to_string(id_poorly_excited.size()))
      << "), " << (id_from_log ? "held-out" : "validation") << " torque RMS [" << list(id_validation_rms_torque)
      << "] (the nominal model's [" << list(id_nominal_validation_rms_torque) << "])\n";
    // Where the nominal model predicts the held-out torque better, the fit has learnt the
    // data's noise in what they do not excite: say so, and what helps.
    std::string worse;
    int joints = 0;
    const std::size_t n = std::min(id_validation_rms_torque.size(), id_nominal_validation_rms_torque.size());
    for (std::size_t j = 0; j < n; ++j)
      if (id_validation_rms_torque[j] > 1.1 * id_nominal_validation_rms_torque[j]) {
        worse += " " + std::to_string(j + 1);
        ++joints;
      }
    if (joints > 0) {
      s << "  identify  the nominal model predicts the " << (id_from_log ? "held-out" : "validation")
        << " torque better on joint" << (joints > 1 ? "s" : "") << worse << ": ";
      if (!id_poorly_excited.empty())
        s << id_poorly_excited.size() << " of " << id_base_parameters << " base parameters are poorly excited; ";
      s << (id_consistent ? ""
                          : "the consistent fit (identify --consistent, identification.consistent: true) keeps the "
                            "nominal model where the data say nothing, ")
        << "robotune excite designs a richer excitation\n";
    }
  }
  if (id_samples > 0 && id_consistent) {
    s << "  identify  consistent fit: every link a physical body " << (id_physically_consistent ? "yes" : "NO")
      << "; differs from the linear fit by " << id_consistent_max_shift << " std dev at most";
    if (!id_consistent_differs.empty()) s << " (" << id_consistent_differs.size() << " base parameters beyond 3)";
    s << "; the linear fit's model is " << (id_linear_nonphysical_links.empty() ? "physical" : "not physical on links");
    for (int l : id_linear_nonphysical_links) s << " " << l;
    s << "\n";
  }
  for (const ChainClosedLoop& c : closed_loop)
    s << "  identify  " << c.controller << std::string(c.controller.size() < 16 ? 16 - c.controller.size() : 1, ' ')
      << " cost on identified " << c.identified << ", nominal " << c.nominal << ", exact " << c.exact << "\n";
  if (tuned) {
    s << "  tune      " << tune_optimizer << " (" << choice_name(tune_controller) << "): " << choice_name(tune_status) << (tune_message.empty() ? "" : " (" + tune_message + ")") << ", cost "
      << tune_baseline_cost << " -> " << tune_tuned_cost << " (" << tune_tuned_cost / tune_baseline_cost << "x) in "
      << tune_simulations << " simulations";
    if (tune_scenarios > 1) s << " (" << tune_scenarios << " scenarios per evaluation)";
    s << ", " << tune_wall_time_s << " s; gains";
    for (std::size_t j = 0; j < tune_gain_names.size(); ++j) s << " " << tune_gain_names[j] << " = " << tune_gains[j];
    s << "\n";
  }
  return s.str();
}

}  // namespace robotune
