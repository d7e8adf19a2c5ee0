// The subcommands on a robot file's problem (chain_commands.hpp).

#include "chain_commands.hpp"

#include <cmath>
#include <exception>
#include <iostream>

#include "common.hpp"
#include "robotune/error.hpp"
#include "robotune/io/output_folder.hpp"
#include "robotune/report/chain_report.hpp"

namespace robotune::cli {

nlohmann::json chain_summary_json(const ChainPipelineSummary& s) {
  nlohmann::json j;
  j["problem"] = s.problem;
  j["robot"] = {{"file", s.robot}, {"dof", s.dof}, {"task", choice_name(s.task)}, {"space", choice_name(s.space)}};
  j["controller"] = {{"model", s.controller_model}, {"setpoints", choice_name(s.setpoints)}};
  j["plan"]["arrival_time"] = s.arrival_time;
  j["plan"]["closest_approach"] = s.closest_approach;
  if (s.has_clik)
    j["clik"] = {{"max_position_error", s.clik_max_position_error},
                 {"max_orientation_error", s.clik_max_orientation_error},
                 {"min_joint_limit_margin", s.min_joint_limit_margin},
                 {"min_joint_limit_margin_without_null_space", s.min_joint_limit_margin_without_null_space},
                 {"joint_limit_margins", s.joint_limit_margins},
                 {"redundancy", s.redundancy},
                 {"null_space", s.null_space},
                 {"joint_limits_violated", s.limits_violated},
                 {"damped_steps", s.damped_steps}};
  for (const ChainCaseSummary& c : s.cases)
    j["simulate"][c.name] = {{"status", c.status},
                             {"message", c.message},
                             {"max_abs_joint_error", c.max_abs_joint_error},
                             {"peak_torque", c.peak_torque},
                             {"cost", c.cost},
                             {"max_position_error", c.max_position_error},
                             {"max_orientation_error", c.max_orientation_error}};
  if (s.id_samples > 0) {
    j["identify"] = {{"samples", s.id_samples},
                     {"base_parameters", s.id_base_parameters},
                     {"max_relative_error", s.id_max_relative_error},
                     {"poorly_excited", s.id_poorly_excited},
                     {"validation_rms_torque", s.id_validation_rms_torque},
                     {"nominal_validation_rms_torque", s.id_nominal_validation_rms_torque},
                     {"condition_number", s.id_condition_number},
                     {"filter_cutoff", s.id_filter_cutoff},
                     {"physically_consistent", s.id_physically_consistent},
                     {"consistent", s.id_consistent},
                     {"linear_nonphysical_links", s.id_linear_nonphysical_links}};
    j["identify"]["source"] = s.id_from_log ? s.id_log : "generated";
    if (s.id_from_log) j["identify"].erase("max_relative_error");  // a log has no truth
    j["identify"]["friction"] = s.id_friction;
    if (!s.id_offsets.empty()) {
      j["identify"]["offsets"] = s.id_offsets;
      j["identify"]["offset_std_dev"] = s.id_offset_std_dev;
    }
    if (s.id_from_log)
      j["identify"]["log"] = {{"file", s.id_log},
                              {"validation_file", s.id_validation_log},
                              {"validation", s.id_validation_log == s.id_log ? "held_out_block" : "second_log"},
                              {"validation_starts_at", s.id_split_time},
                              {"validation_samples", s.id_validation_samples},
                              {"step", s.id_log_step},
                              {"gaps", s.id_log_gaps},
                              {"longest_gap", s.id_log_longest_gap},
                              {"resampled", s.id_log_resampled},
                              {"fit_segments", s.id_fit_segments},
                              {"validation_segments", s.id_validation_segments},
                              {"derivatives", s.id_derivatives},
                              {"filter_cutoff", s.id_log_cutoff},
                              {"cutoff_from_spectrum", s.id_cutoff_from_spectrum}};
    if (s.id_consistent) {
      j["identify"]["consistent_differs"] = s.id_consistent_differs;
      j["identify"]["consistent_max_shift"] = s.id_consistent_max_shift;
      j["identify"]["consistent_report"] = s.id_consistent_report;
    }
    for (const ChainClosedLoop& c : s.closed_loop)
      j["identify"]["closed_loop"][c.controller] = {
          {"cost_identified", c.identified}, {"cost_nominal", c.nominal}, {"cost_exact", c.exact}};
  }
  if (s.tuned) {
    j["tune"] = {{"controller", choice_name(s.tune_controller)}, {"optimizer", s.tune_optimizer},
                 {"status", choice_name(s.tune_status)},         {"baseline_cost", s.tune_baseline_cost},
                 {"tuned_cost", s.tune_tuned_cost}, {"simulations", s.tune_simulations},
                 {"scenarios", s.tune_scenarios},   {"gradient_evaluations", s.tune_gradient_evaluations},
                 {"wall_time_s", s.tune_wall_time_s}};
    j["tune"]["message"] = s.tune_message;  // empty unless the tuning failed (as the SCARA's)
    for (std::size_t k = 0; k < s.tune_gain_names.size(); ++k) j["tune"]["gains"][s.tune_gain_names[k]] = s.tune_gains[k];
  }
  return j;
}

Eigen::VectorXd parse_joint_values(const std::string& option, const std::string& text, int n, bool allow_zero) {
  const std::vector<std::string> items = split_option_list(option, text);
  if (items.size() != 1 && static_cast<int>(items.size()) != n)
    throw Error(option + " " + text + ": " + std::to_string(items.size()) + " values given; the robot has " +
                std::to_string(n) + " joints (give one value for all or " + std::to_string(n) + ")");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    const std::string& item = items[items.size() == 1 ? 0 : static_cast<std::size_t>(i)];
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !std::isfinite(x) || x < 0.0 || (x == 0.0 && !allow_zero))
      throw Error(option + " " + text + ": '" + item + "' is not a finite number " + (allow_zero ? ">= 0" : "> 0"));
    v(i) = x;
  }
  return v;
}

void reject_options(const std::string& command, const Problem& problem, const std::vector<UnsupportedOption>& options) {
  for (const UnsupportedOption& o : options)
    if (o.given)
      throw Error(command + " " + o.option + ": not taken on " + problem.source + ", whose robot is the file " +
                  problem.robot.file->path + ": " + o.reason);
}

ChainCommandResult run_chain_command(const std::string& command, const Problem& problem, const std::string& out_dir,
                                     bool json, const ChainCommandStages& stages,
                                     bool (*commit_if)(const ChainPipelineSummary&)) {
  OutputFolder out(out_dir, command);  // writable and locked before the work; all or nothing
  const bool progress = stderr_is_terminal() && !json;
  ChainCommandResult r;
  ChainPipelineIo io;
  io.stage = [&](const std::string& name) {
    r.files[name] = out.final_path(name);
    return out.stage(name);
  };
  io.progress = [&](const std::string& what) {
    if (progress) std::cerr << "robotune " << command << ": " << what << "..." << std::endl;
  };
  io.last_stage = stages.last;
  io.all_stages = stages.all_stages;
  io.identification_closed_loop = stages.identification_closed_loop;
  io.identification_log = stages.identification_log;
  io.validation_log = stages.validation_log;
  io.scenario_distributor = stages.scenario_distributor;
  r.summary = run_chain_pipeline(problem, io);
  if (commit_if && !commit_if(r.summary)) {
    r.files.clear();
    return r;
  }
  if (stages.plot) {
    io.progress("rendering the figures");
    for (const std::string& f : figure_files(plot_chain_run(problem, r.summary, out.staging_dir())))
      r.figures.push_back(out.published(f));
  }
  // A tuning stopped by Ctrl-C keeps what it found (its summary says "interrupted").
  out.commit(r.summary.tuned && r.summary.tune_status == TuningStatus::kInterrupted);
  return r;
}

}  // namespace robotune::cli
