#pragma once
// The subcommands on a problem whose robot is a file (robot.file): each runs the library's
// main job (run_chain_pipeline) up to its own stage and prints that stage's part of the
// summary. The SCARA's commands keep their own code (cmd_*.cpp).

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/problem.hpp"

namespace robotune::cli {

//! The whole summary as `robotune run --json` prints it (the keys of issue 13).
nlohmann::json chain_summary_json(const ChainPipelineSummary& s);

//! A usage error (exit 2) for the first option in `given` that is set: `command`'s options
//! that a robot file's problem does not take (yet), each with the reason.
struct UnsupportedOption {
  std::string option;
  bool given = false;
  std::string reason;
};
void reject_options(const std::string& command, const Problem& problem, const std::vector<UnsupportedOption>& options);

//! "V" or "V1,…,Vn" given to `option` for a chain of n joints: one value fills every joint;
//! each finite and > 0 (>= 0 with `allow_zero`). An Error naming the option otherwise.
Eigen::VectorXd parse_joint_values(const std::string& option, const std::string& text, int n, bool allow_zero);

struct ChainCommandResult {
  ChainPipelineSummary summary;
  std::map<std::string, std::string> files;  //!< name (plan.csv, …) → final path; empty when not committed
  std::vector<std::string> figures;           //!< with `plot`: every figure file (PNG, SVG), final paths

  //! The final path of `name`, or "" when it was not written.
  std::string file(const std::string& name) const {
    const auto it = files.find(name);
    return it == files.end() ? std::string() : it->second;
  }
};

//! What run_chain_command runs: up to `last`, every stage before it (`run`) or only those
//! it needs (the separate commands, see ChainPipelineIo).
struct ChainCommandStages {
  ChainStage last = ChainStage::kTune;
  bool all_stages = false;
  bool identification_closed_loop = true;
  //! Also draw the figures of the stages that ran (report/chain_report.hpp; `--plot`).
  bool plot = false;
  //! Identification from a recorded log (`identify --data`, ChainPipelineIo).
  std::shared_ptr<const JointLog> identification_log, validation_log;
  //! Where the tuning cost's scenarios run (ChainPipelineIo; `tune` under mpirun).
  ScenarioDistributor scenario_distributor;
};

//! Runs the main job on `problem` for `robotune <command>`, with the outputs in `out_dir`
//! (all or nothing: committed only when `commit_if` holds for the summary) and progress on
//! a terminal.
ChainCommandResult run_chain_command(const std::string& command, const Problem& problem, const std::string& out_dir,
                                     bool json, const ChainCommandStages& stages,
                                     bool (*commit_if)(const ChainPipelineSummary&) = nullptr);

}  // namespace robotune::cli
