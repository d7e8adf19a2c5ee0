#pragma once
//! The main job on a robot given as a file (issue 13): plan the via-point path (position and
//! orientation), second-order CLIK on the task (with the null-space motion on redundant arms),
//! the three control cases of the seed (inverse dynamics on the exact and on the nominal
//! model, robust control on the nominal model), identification of the base parameters and
//! the closed loop on the identified model, and the tuning of the problem's controller.
//! `robotune run --problem FILE` is a thin consumer of run_chain_pipeline.
//!
//! The job is compiled per joint count, with fixed-size storage in every time step: for 1 to
//! 8 joints by default, and for the counts CMake's ROBOTUNE_CHAIN_JOINT_COUNTS lists (1 to
//! kMaxChainJobJoints). A robot of a count this build lacks is an Error that names the setting.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robotune/clik/task_kind.hpp"
#include "robotune/control/controller_type.hpp"
#include "robotune/identification/joint_log.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/simulation/setpoint_source.hpp"
#include "robotune/trajectory/path_space.hpp"
#include "robotune/tuning/scenario_terms.hpp"
#include "robotune/tuning/tuning_status.hpp"

namespace robotune {

//! The stages of the main job, in order. A command that stops at a stage runs the stages
//! before it that it needs (see ChainPipelineIo::last_stage).
enum class ChainStage { kPlan, kClik, kSimulate, kIdentify, kTune };

//! One identified base parameter (a combination of the chain's standard parameters).
struct ChainBaseParameter {
  std::string name;  //!< the combination, e.g. "Izz1 + 0.5 m2"
  double estimate = 0.0, truth = 0.0, std_dev = 0.0, relative_error = 0.0;  //!< of the linear fit
  bool poorly_excited = false;
  double consistent_estimate = 0.0;  //!< what the consistent fit's model implies (when it ran)
  double relative_std_dev = 0.0;     //!< std_dev / |estimate|
};

//! One closed-loop run.
struct ChainCaseSummary {
  std::string name;                         //!< e.g. "inverse_dynamics_exact"
  std::string status;                       //!< simulation_status_name
  std::string message;                      //!< what stopped the run (empty when it ran to the end)
  std::vector<double> max_abs_joint_error;  //!< max |q̃_i| [rad or m]
  std::vector<double> peak_torque;          //!< max |τ_i| [N m or N]
  double cost = 0.0;
  double max_position_error = 0.0;     //!< tool against the desired pose [m]
  double max_orientation_error = 0.0;  //!< angle of R_dᵀR [rad]
};

//! The closed loop of one controller on the identified, nominal and exact models (costs).
struct ChainClosedLoop {
  std::string controller;
  double identified = 0.0, nominal = 0.0, exact = 0.0;
};

struct ChainPipelineSummary {
  std::string problem, robot;
  TaskKind task = TaskKind::kPose;
  PathSpace space = PathSpace::kOperational;
  int dof = 0;
  //! controller.model: "nominal", "exact" or the model file (io/chain_model_file.hpp) that
  //! replaces the nominal model in the cases named *_nominal, identification's prior and tuning.
  std::string controller_model = "nominal";
  SetpointSource setpoints = SetpointSource::kClik;  //!< the simulation's setpoints: clik, ik or path (joint space)
  // plan
  double arrival_time = 0.0;
  std::vector<double> closest_approach;  //!< of the tool position path to each waypoint [m]
  // clik
  bool has_clik = false;  //!< false for a joint-space path
  double clik_max_position_error = 0.0, clik_max_orientation_error = 0.0;
  double min_joint_limit_margin = 0.0;
  std::vector<double> joint_limit_margins;  //!< per joint, the smallest along the CLIK
  int clik_order = 2, clik_samples = 0;
  double min_joint_limit_margin_without_null_space = 0.0;  //!< = the above unless redundant
  int redundancy = 0;
  bool null_space = false;
  bool limits_violated = false;
  int damped_steps = 0;
  // simulate
  std::vector<ChainCaseSummary> cases;
  // identify
  int id_samples = 0, id_base_parameters = 0;
  double id_max_relative_error = 0.0;   //!< over the well-excited base parameters
  std::vector<std::string> id_poorly_excited;
  std::vector<ChainBaseParameter> id_parameters;
  std::vector<double> id_validation_rms_torque;
  //! The nominal model's own RMS on the same samples (the problem's model, before identification).
  std::vector<double> id_nominal_validation_rms_torque;
  double id_condition_number = 0.0;
  double id_filter_cutoff = 0.0;  //!< the derivative filter's cutoff [Hz]; 0: none (noise-free encoders)
  //! From a recorded log: the files, how they were read (identification/chain_identification.hpp).
  bool id_from_log = false;
  std::string id_log, id_validation_log, id_derivatives;
  double id_log_step = 0.0, id_log_cutoff = 0.0, id_log_longest_gap = 0.0, id_split_time = 0.0;
  bool id_cutoff_from_spectrum = false, id_log_resampled = false;
  int id_log_gaps = 0, id_fit_segments = 0, id_validation_segments = 0, id_validation_samples = 0;
  //! Every link of the identified model is a physical body and its drive parameters are ≥ 0.
  bool id_physically_consistent = false;
  bool id_consistent = false;  //!< the log-Cholesky fit ran (identification.consistent) and gave the model
  //! The links (1-based) where the linear fit's model is not a physical body.
  std::vector<int> id_linear_nonphysical_links;
  //! With the consistent fit: the base parameters where it differs from the linear fit by
  //! more than 3 of the linear fit's standard deviations, and the largest such difference.
  std::vector<std::string> id_consistent_differs;
  double id_consistent_max_shift = 0.0;
  std::string id_consistent_report;  //!< Ceres' BriefReport of the consistent fit
  std::string id_friction = "model";  //!< the friction the fit took (identification.friction)
  std::vector<double> id_offsets, id_offset_std_dev;  //!< per joint, with friction: coulomb or offset
  std::vector<ChainClosedLoop> closed_loop;  //!< robust, then inverse dynamics
  // tune
  bool tuned = false;
  ControllerType tune_controller = ControllerType::kRobust;
  std::string tune_optimizer;
  TuningStatus tune_status = TuningStatus::kSuccess;
  std::string tune_message;  //!< the solver's or the cost's words where the tuning failed
  double tune_baseline_cost = 0.0, tune_tuned_cost = 0.0, tune_wall_time_s = 0.0;
  int tune_simulations = 0, tune_failed = 0;
  int tune_gradient_evaluations = 0;  //!< evaluations with the exact gradient (Ipopt, LD_*)
  int tune_scenarios = 0;  //!< plants each cost evaluation runs (tuning.scenarios or scenario_set; 1 without)
  std::vector<std::string> tune_gain_names;  //!< the free gains
  std::vector<double> tune_gains;            //!< their tuned values
  std::vector<double> tune_history;          //!< the cost of every evaluation, in order (the baseline's not included)
  double wall_time_s = 0.0;

  //! The lines `robotune run` prints.
  std::string brief_report() const;
};

// ScenarioTerm, ScenarioDistributor, scenario_threads, batch_scenario_terms and
// reduce_scenario_terms: robotune/tuning/scenario_terms.hpp.


struct ChainPipelineIo {
  //! Where to write the output file `name` (plan.csv, clik.csv, log_<case>.csv,
  //! identified_base_parameters.csv, identified.yaml, history.csv); empty: write nothing.
  std::function<std::string(const std::string& name)> stage;
  //! Called with a short description before each stage (progress on a terminal).
  std::function<void(const std::string& what)> progress;
  //! The last stage to run. Plan and CLIK always run up to it; simulating the three cases and
  //! identifying run when they are the last stage or when `all_stages` is set (tuning
  //! needs neither).
  ChainStage last_stage = ChainStage::kTune;
  bool all_stages = true;
  //! Identification also runs the closed loop on the identified model (robust and inverse
  //! dynamics against the nominal and exact models).
  bool identification_closed_loop = true;
  //! Identification from a recorded log (robotune identify --data) instead of generated data:
  //! the log, an optional second log to validate on (else a held-out block at the log's end,
  //! identification.validation_fraction), both read by load_problem_log.
  std::shared_ptr<const JointLog> identification_log, validation_log;
  //! The tuning's start: 0, the controller section's gains; else the point
  //! random_point_in_box(lower, upper, tune_start_seed) of the optimizer's box (`robotune bench`).
  unsigned tune_start_seed = 0;
  //! Where the scenarios of each evaluation of the tuning cost run; empty: here, in order.
  ScenarioDistributor scenario_distributor;
};

//! The largest joint count the main job can be compiled for (ROBOTUNE_CHAIN_JOINT_COUNTS).
inline constexpr int kMaxChainJobJoints = 12;

//! The joint counts this build has the main job for, ascending (1 to 8 by default).
std::vector<int> chain_pipeline_joint_counts();

//! Reads a log of `problem`'s robot (robot.file) with `format`'s columns and units: the
//! joint types (revolute or prismatic), and for currents (tau=A) the robot's gear ratios
//! and identification.torque_constants (an Error naming the key when the problem has none).
JointLog load_problem_log(const Problem& problem, const std::string& path, JointLogFormat format);

//! Runs the main job on `problem` (robot.file set; Error otherwise).
ChainPipelineSummary run_chain_pipeline(const Problem& problem, const ChainPipelineIo& io = {});

//! The tuning cost of a robot file's problem, as the tuning stage minimizes it: J with the
//! peak-command penalty, the mean or the worst over the scenarios, as a function of the
//! optimizer's coordinates x (the free gains; log10 of those on a log scale), with its exact
//! gradient (ceres::Jet through every closed loop, in passes of four derivative directions).
//! This is what Ipopt and NLopt's LD_* methods use on a chain.
class ChainTuningCost {
 public:
  virtual ~ChainTuningCost() = default;
  virtual std::vector<std::string> names() const = 0;  //!< the free gains, in x's order
  //! x of the controller section's gains (clamped into the box; the mean of the per-joint
  //! gains where x has one shared gain).
  virtual Eigen::VectorXd start() const = 0;
  virtual Eigen::VectorXd lower() const = 0;
  virtual Eigen::VectorXd upper() const = 0;
  //! J at the controller section's gains: J(start()) when the box and the free gains hold them.
  virtual double baseline_cost() const = 0;
  virtual int scenarios() const = 0;                   //!< closed loops per evaluation
  //! J(x), and ∂J/∂x into *gradient when it is not null. Throws Interrupted on Ctrl-C.
  //! With a scenario distributor, the scenarios run where it has them run.
  virtual double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* gradient = nullptr) const = 0;
  //! J at each of the points, the values evaluate(x) gives bit for bit, computed as one
  //! batch: with a scenario distributor (or on evaluation_threads() threads when it is more
  //! than 1) all (point, scenario) pairs are spread at once, so a batch of single-scenario
  //! points runs in parallel too: the tuning stage evaluates pagmo_pso_gen's generations the
  //! same way. This default evaluates the points one after the other.
  virtual std::vector<double> evaluate_batch(const std::vector<Eigen::VectorXd>& points) const;
  //! The terms of the listed scenarios at x (with their gradients when `gradient`), here:
  //! what a rank computes of a distributed evaluation; an empty x is the baseline (see
  //! ScenarioDistributor). A failed scenario's term is what it ran, flagged failed: the
  //! reduction adds the failure penalty. Throws Error on an index out of range.
  //! This default throws Error: a cost that does not split into scenario terms.
  virtual std::vector<ScenarioTerm> scenario_terms(const Eigen::VectorXd& x, const std::vector<int>& indices,
                                                   bool gradient) const;
  //! True when the cost is the worst over the scenarios (tuning.aggregate: worst), else the
  //! mean. This default says the mean: a worst-case cost must override it, or terms reduced
  //! with reduce_scenario_terms(…, worst_case(), …) come out as their mean.
  virtual bool worst_case() const { return false; }
  //! Where evaluate runs the scenarios from now on (empty: here, in order). This default
  //! takes an empty distributor and throws Error on any other: a cost that does not
  //! distribute its scenarios.
  virtual void set_scenario_distributor(ScenarioDistributor distributor);
};

//! How make_chain_tuning_cost builds the cost.
struct ChainTuningCostOptions {
  //! Where its scenarios run from the start, the baseline's included (as
  //! set_scenario_distributor sets it later; empty: here, on evaluation_threads() threads).
  ScenarioDistributor distributor;
  //! false: a cost that only computes scenario terms for another process's cost of the same
  //! problem (a rank of mpirun serving rank 0): no baseline runs (baseline_cost() is 0), and
  //! its terms leave the failure penalty to the reduction (rank 0 adds it), so only start(),
  //! scenarios() and scenario_terms() are of use.
  bool baseline = true;
};

//! Plans, runs the CLIK and the setpoints of `problem` (robot.file set) and returns its tuning
//! cost; throws NumericalFailure when the baseline's closed loop fails.
std::unique_ptr<ChainTuningCost> make_chain_tuning_cost(const Problem& problem,
                                                        const ChainTuningCostOptions& options = {});

}  // namespace robotune
