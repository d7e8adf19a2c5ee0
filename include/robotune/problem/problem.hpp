#pragma once
//! A robotune problem: the robot, the plant's and the controller model's payloads, and the
//! sections that configure the trajectory, CLIK, controller, simulation, cost,
//! identification and tuning. Problem files (`problems/*.yaml`) are parsed into this
//! struct by `load_problem`; every field has the seed problem's default.

#include <optional>
#include <string>
#include <vector>

#include "robotune/clik/clik_settings.hpp"
#include "robotune/clik/task_kind.hpp"
#include "robotune/control/controller_type.hpp"
#include "robotune/identification/derivative_method.hpp"
#include "robotune/identification/excitation_kind.hpp"
#include "robotune/identification/friction_fit.hpp"
#include "robotune/identification/derivative_method.hpp"
#include "robotune/identification/robust_loss.hpp"
#include "robotune/model/chain_description.hpp"
#include "robotune/model/joint_limits.hpp"
#include "robotune/model/scara.hpp"
#include "robotune/robot/motor_overrides.hpp"
#include "robotune/simulation/integrator.hpp"
#include "robotune/simulation/setpoint_source.hpp"
#include "robotune/trajectory/path_space.hpp"
#include "robotune/tuning/tuning_choices.hpp"
#include "robotune/types.hpp"

namespace robotune {

using Vec4 = Vector<double, 4>;
using Vec3 = Vector<double, 3>;

//! A robot given as a file (issue 12 item 3, the start of issue 13 item 1):
//!
//!   robot:
//!     file: ../robots/scara_seed.urdf   # URDF or DH table (YAML), relative to the problem file
//!     base: base_link                   # URDF only; default the root link
//!     tip: tool0                        # URDF only; default the only leaf
//!     drives:                           # optional, by joint name; each value overrides
//!       joint3: {gear_ratio: 50, rotor_inertia: 0.01, rotor_mass: 0, armature_only: false,
//!                viscous: 25, coulomb: 0}     # or coulomb: [c_pos, c_neg], coulomb_width: w
//!     mount: {xyz: [0, 0, 1.2], rpy: [pi, 0, 0]}   # optional: the base's pose in the world
//!     gravity: [0, 0, -9.81]            # optional: in the world frame [m/s²]
//!
//! `drives` are the JointDriveOverride fields (robot/motor_overrides.hpp); `viscous` and
//! `coulomb` are the friction seen at the joint (for a rotor-side viscous coefficient F_m,
//! write k_r² F_m) and replace the URDF's `<dynamics damping friction>`; `coulomb` is one
//! magnitude or the pair [for q̇ > 0, for q̇ < 0], and `coulomb_width` the w of its sign
//! tanh(q̇/w) [rad/s or m/s] (default 1e-3; FrictionDescription). The limits and tool
//! frame are the robot file's. `mount` (a wall- or ceiling-mounted arm; `rpy` or
//! `quaternion` [w, x, y, z]) is composed into the first joint's origin, so that the chain's
//! base frame is the world frame in which waypoints, CLIK and gravity are written; `gravity`
//! replaces the robot file's (default [0, 0, −9.81] in the world frame, whatever the mount).
struct RobotFile {
  std::string path;                        //!< as resolved against the problem file's folder
  std::string base, tip;                   //!< URDF links (empty: the defaults above)
  std::vector<JointDriveOverride> drives;  //!< in file order
  std::string origin;                      //!< the problem file that sets `robot.file`
  int line = 0;                            //!< line of `robot.file` in that file
  //! The base's pose in the world (robot.mount; identity when absent).
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  ChainDescription chain;                  //!< the loaded chain, drives and mount applied
};

//! The robot: its model type and parameters, and its limits.
struct RobotSection {
  //! Model type: "scara" (the parameters below), or "chain" when `file` is set.
  std::string type = "scara";
  //! Physical parameters of the SCARA (spec §2).
  ScaraParameters scara;
  //! Joint position and force/torque limits (spec §2).
  JointLimits<4> limits;
  //! Set when the robot is a URDF or DH file; then `scara` and `limits` are unused. The
  //! pipeline on a chain (pipeline/chain_pipeline.hpp) and `robotune model`/`ik` evaluate it;
  //! the SCARA-only functions below refuse it (require_scara_robot).
  std::optional<RobotFile> file;
};

//! One waypoint of the operational-space path.
struct Waypoint {
  Vec3 position = Vec3::Zero();  //!< [px, py, pz] [m]
  std::optional<double> phi;     //!< yaw φ [rad]; held from the previous waypoint if absent
  double time = 0.0;             //!< nominal time t_j [s]
  int line = 0;                  //!< line in the problem file (0: not from a file)
};

//! The trapezoidal via-point path of spec §5.
struct TrajectorySection {
  //! Path space: operational (the SCARA's waypoints are [px, py, pz, φ]) or joint.
  PathSpace space = PathSpace::kOperational;
  std::vector<Waypoint> waypoints;
  //! Joint-space waypoints (space = joint) [rad, rad, m, rad].
  std::vector<Vec4> joint_waypoints;
  std::vector<double> joint_times;
  std::vector<int> joint_lines;  //!< line of each joint waypoint in the problem file
  //! Acceleration factor k ≥ 1 of every segment: a = 4 k L / T².
  double acceleration_factor = 1.25;
  //! Anticipation δt_j of each transition j = 1..N−1 [s] (one value: every transition).
  std::vector<double> anticipation{0.2};
  //! End of the run [s] (the path rests at its last point after it arrives).
  double duration = 4.0;
  //! Step of the plan and CLIK samples written to CSV [s].
  double sample_step = 0.001;
};

//! Closed-loop inverse kinematics (spec §6).
struct ClikSection {
  int order = 2;                       //!< 1 or 2
  ClikMethod method = ClikMethod::kInverse;  //!< first order: inverse or transpose
  Vec4 gain = Vec4::Constant(500.0);   //!< first-order K [1/s]
  Vec4 kp = Vec4::Constant(2500.0);    //!< second-order K_P [1/s²]
  Vec4 kd = Vec4::Constant(100.0);     //!< second-order K_D [1/s]
  double step = 0.001;                 //!< integration step [s]
  //! Damped least squares is used where |sin θ2| falls below this threshold.
  double singularity_threshold = 0.05;
  //! Maximum damping factor λ² of the damped least-squares inverse.
  double damping = 1e-4;
};

//! The controller and its gains (spec §7).
struct ControllerSection {
  //! pd-gravity, inverse-dynamics or robust.
  ControllerType type = ControllerType::kRobust;
  Vec4 kp = Vec4::Constant(100.0);  //!< K_P [1/s²]
  Vec4 kd = Vec4::Constant(20.0);   //!< K_D [1/s]
  double rho = 70.0;                //!< robust term amplitude ρ [rad/s² or m/s²]
  double eps = 0.06;                //!< boundary-layer width ε
  double p_scale = 1.0;             //!< P = p_scale · I (8×8) in Hᵀ Q + Q H = −P
  //! Controller model: "nominal" (controller_model payload), "exact" (the plant's), or a
  //! path to a model file written by identification.
  std::string model = "nominal";
  //! Setpoint source: clik (second-order CLIK) or ik (inverse kinematics: the SCARA's closed
  //! form, a chain's numerical IK); a joint-space path is its own setpoints.
  SetpointSource setpoints = SetpointSource::kClik;
  //! Controller sample period [s]; 0 = continuous (evaluated at every integrator stage).
  double sample_period = 0.0;
};

//! The simulated plant run.
struct SimulationSection {
  Integrator integrator = Integrator::kRk4;  //!< rk4 (fixed step) or dopri5 (adaptive)
  double step = 0.001;               //!< RK4 step, and output step of dopri5 [s]
  double duration = 4.0;             //!< simulated time [s]
  double rel_tol = 1e-9;             //!< dopri5 relative tolerance
  double abs_tol = 1e-11;            //!< dopri5 absolute tolerance
  bool saturate = true;              //!< clamp τ to the effort limits
  Vec4 noise_q = Vec4::Zero();       //!< std dev of measurement noise on q [rad, m]
  Vec4 noise_qd = Vec4::Zero();      //!< std dev of measurement noise on q̇ [rad/s, m/s]
  unsigned seed = 1;                 //!< noise seed
  //! What leaving the joint limits does: stop ends the run with a status, record notes the
  //! first excursion and goes on.
  JointLimitAction on_joint_limit = JointLimitAction::kStop;
  //! A state above this norm counts as a runaway.
  double divergence_threshold = 1e6;
};

//! The tracking cost of a run (see simulation/metrics.hpp):
//! cost = (1/T)∫ q̃ᵀ W q̃ dt + λ (1/T)∫ (τ/τmax)ᵀ(τ/τmax) dt + μ Σ_i chattering_i / τmax_i.
struct CostSection {
  Vec4 weights = Vec4::Ones();  //!< W = diag(weights) [1/rad² or 1/m²]
  double effort_weight = 0.0;   //!< λ
  double chattering_weight = 0.0;  //!< μ
};

//! Identification settings (issue 5).
struct IdentificationSection {
  ExcitationKind excitation = ExcitationKind::kFourier;  //!< seed or fourier
  double period = 4.0;                 //!< Fourier period [s]
  int harmonics = 3;                   //!< Fourier harmonics per joint
  double duration = 8.0;               //!< length of the generated log [s]
  double validation_duration = 4.0;    //!< length of the validation log [s]
  Vec4 noise_q = Vec4::Constant(1e-6);    //!< std dev of measured q [rad, m] (a 20-bit encoder)
  Vec4 noise_tau = Vec4::Constant(0.05);  //!< std dev of measured τ [N m, N]
  unsigned seed = 7;
  RobustLoss loss = RobustLoss::kNone;  //!< none, huber or cauchy
  double loss_scale = 1.0;             //!< loss scale [N m]
  //! Zero-phase low-pass cutoff [Hz]: the SCARA's; a robot file's generated data choose theirs
  //! and a log's comes from its spectrum unless the file writes it (filter_cutoff_given).
  double filter_cutoff = 20.0;
  bool physically_consistent = true;  //!< the SCARA's bounded fit (base parameters >= 0)
  //! Robot files: also the log-Cholesky fit, whose physical model becomes the identified one.
  bool consistent = false;
  double prior_weight = 1e-6;  //!< its prior's relative weight (the nominal model)
  bool filter_cutoff_given = false;  //!< the file writes filter_cutoff (a log's is otherwise chosen from its spectrum)
  //! Recorded logs (robot files, robotune identify --data): the derivative estimator and the
  //! share of the log's time held out at its end for validation.
  DerivativeMethod derivatives = DerivativeMethod::kFilter;
  double validation_fraction = 0.25;
  //! An excitation file (robotune excite) the generated identification follows instead of its
  //! random Fourier design; relative to the problem file that writes it. Empty: none.
  std::string excitation_file;
  int excite_evaluations = 10000;  //!< robotune excite's optimizer budget (all starts and the polish)
  int excite_starts = 4;           //!< robotune excite's optimizer runs from the best random draws
  FrictionFit friction = FrictionFit::kModel;  //!< the friction a robot file's fit takes
  //! Robot files' generated data: K_P [1/s²] and K_D [1/s] of the inverse-dynamics controller
  //! on the nominal model that makes the plant follow the excitation. Its tracking error is
  //! the model's (the payload it does not know): on the Panda problem, following robotune
  //! excite's design, 400 and 40 lag the wrist by up to 0.26 rad and the fit's condition
  //! number is 54, 2500 and 100 give 34 (the design's own: 26).
  double excitation_kp = 400.0, excitation_kd = 40.0;
};

//! One scenario of a tuning scenario set, written by hand (tuning.scenarios) or generated
//! (tuning.scenario_set, problem/scenario_set.hpp).
struct Scenario {
  double payload = 5.0;       //!< plant payload [kg]
  double mass_scale = 1.0;    //!< scale of the plant's link masses and inertias
  unsigned noise_seed = 1;    //!< measurement-noise seed
  //! The payload's centre of mass in the tool frame [m] (robot files only; unset: the
  //! plant's plant.payload_com). The SCARA's payload is a point mass on the quill's axis.
  std::optional<Vec3> payload_com;
};

//! A free gain of the tuning problem, with its bounds.
struct FreeGain {
  //! "kp" / "kd" (one parameter per joint), "kp_shared" / "kd_shared" (one for all
  //! joints), "kp1".."kp4", "kd1".."kd4", "rho", "eps" or "p_scale".
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = true;  //!< optimize log10 of the gain
};

//! Settings every tuning run applies on top of the problem's controller, simulation and
//! cost sections (absent: keep the problem's).
struct TuningEvaluation {
  std::optional<double> sample_period;  //!< controller ZOH period [s]
  std::optional<Vec4> noise_q;          //!< measurement noise on q [rad, m]
  std::optional<Vec4> noise_qd;         //!< measurement noise on q̇ [rad/s, m/s]
  std::optional<Vec4> weights;          //!< cost W
  std::optional<double> effort_weight;  //!< cost λ
  std::optional<double> chattering_weight;  //!< cost μ
  std::optional<SetpointSource> setpoints;  //!< clik or ik
};

//! Gain tuning (issue 6).
struct TuningSection {
  ControllerType controller = ControllerType::kRobust;  //!< the controller whose gains are tuned
  std::vector<FreeGain> free;          //!< empty: kp, kd per joint, rho, eps (defaults)
  std::string optimizer = "LN_BOBYQA";
  int max_evaluations = 300;           //!< simulations of the objective (per start)
  unsigned seed = 1;                   //!< optimizer randomness and random starts
  std::vector<Scenario> scenarios;     //!< empty: the problem's plant alone
  ScenarioAggregate aggregate = ScenarioAggregate::kMean;  //!< mean or worst over the scenarios
  TuningConstraint constraint = TuningConstraint::kPenalty;  //!< penalty or inequality (peak |u| ≤ τmax)
  double penalty_weight = 1.0;         //!< weight of the squared constraint violation
  GradientMethod gradient = GradientMethod::kExact;  //!< exact (ceres::Jet) or finite-difference
  TuningEvaluation evaluation;
};

//! A waypoint of a chain's operational path: a tool position and, where the task has one,
//! an orientation (written `rpy: [roll, pitch, yaw]`, R = R_z(yaw) R_y(pitch) R_x(roll), or
//! `quaternion: [w, x, y, z]`; for the position_yaw task also `phi`, R = R_z(φ)); a waypoint
//! without one holds the previous waypoint's.
struct PoseWaypoint {
  Vec3 position = Vec3::Zero();
  std::optional<Eigen::Matrix3d> rotation;
  double time = 0.0;
  int line = 0;
};

//! The per-joint and task settings of a problem whose robot is a file (issue 13), sized by
//! the chain's joint count `dof`: every per-joint key is one number (every joint) or a list
//! of `dof`. For the SCARA (`dof` = 0) the sections' Vec4 fields hold them instead.
struct ChainProblem {
  int dof = 0;
  //! Operational task: position (3 rows), position_yaw (4: vx vy vz ωz) or pose (6).
  TaskKind task = TaskKind::kPose;
  std::vector<PoseWaypoint> waypoints;           //!< trajectory.space = operational
  std::vector<Eigen::VectorXd> joint_waypoints;  //!< trajectory.space = joint
  //! The numerical IK's start for the first waypoint (trajectory.q_start; default: the
  //! middle of each joint's range, 0 where a range is infinite).
  Eigen::VectorXd q_start;
  // clik: order, method, step, damping from ClikSection; gains per task part
  double clik_gain = 500.0;  //!< first order K [1/s]
  double clik_kp_position = 2500.0, clik_kd_position = 100.0;        //!< [1/s², 1/s]
  double clik_kp_orientation = 2500.0, clik_kd_orientation = 100.0;  //!< [1/s², 1/s]
  double clik_singularity_threshold = 1e-2;  //!< smallest singular value of the task Jacobian
  bool null_space = true;             //!< joint-limit avoidance in the null space (redundant arms)
  double null_space_gain = 5000.0;    //!< k_0 on the gradient of the joint-range measure (chain_clik.hpp)
  double null_space_damping = 20.0;   //!< k_v on q̇ in the null space [1/s]
  Eigen::VectorXd controller_kp, controller_kd;  //!< controller.kp, controller.kd
  Eigen::VectorXd noise_q, noise_qd;             //!< simulation.noise_q, noise_qd
  Eigen::VectorXd weights;                       //!< cost.weights
  Eigen::VectorXd id_noise_q, id_noise_tau;      //!< identification.noise_q, noise_tau
  //! identification.torque_constants: k_t per joint [N m/A] for logs of motor currents
  //! (--units tau=A); empty when not given.
  Eigen::VectorXd id_torque_constants;
  //! identification.acceleration_limit: |q̈| per joint for the excitation [rad/s² or m/s²]
  //! (robot files carry none); empty when not given.
  Eigen::VectorXd id_acceleration_limit;
  //! identification.torque_offset: a constant bias of the generated torque log per joint
  //! [N m or N]; empty when not given.
  Eigen::VectorXd id_torque_offset;
  std::optional<Eigen::VectorXd> tuning_noise_q, tuning_noise_qd, tuning_weights;  //!< tuning.evaluation
  //! Payload bodies on the tool frame: centre of mass [m] and inertia about it [kg m²],
  //! tool-frame coordinates (plant.payload_com, plant.payload_inertia: [Ixx, Iyy, Izz] or
  //! [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]); the masses are Problem::plant_payload and
  //! controller_model_payload.
  Vec3 plant_payload_com = Vec3::Zero(), model_payload_com = Vec3::Zero();
  Eigen::Matrix3d plant_payload_inertia = Eigen::Matrix3d::Zero(), model_payload_inertia = Eigen::Matrix3d::Zero();
};

//! A whole problem.
struct Problem {
  //! Where it was read from ("<seed>" for the embedded seed problem).
  std::string source = "<seed>";
  //! FNV-1a 64 hash (16 hex digits) of the text of the problem file and of every file it
  //! extends: a gains file records it to check that it is evaluated on its own problem.
  std::string content_hash;
  std::string name = "scara_seed";
  RobotSection robot;
  double plant_payload = 5.0;             //!< payload the simulated plant carries [kg]
  double controller_model_payload = 0.0;  //!< payload the nominal controller model assumes
  TrajectorySection trajectory;
  ClikSection clik;
  ControllerSection controller;
  SimulationSection simulation;
  CostSection cost;
  IdentificationSection identification;
  TuningSection tuning;
  bool has_tuning_section = false;  //!< the file (or its base) has a tuning section
  //! Settings sized by a robot file's chain (robot.file; dof = 0 for the SCARA).
  ChainProblem chain;
};

//! Throws an Error (naming the problem file, the line of `robot.file` and the file) when
//! the problem's robot is given as a file: what is built for the SCARA alone (the functions
//! below, `bench`, model files and `--model`) does not yet take one; the commands that
//! do go through pipeline/chain_pipeline.hpp.
void require_scara_robot(const Problem& problem);

//! The SCARA model of the plant (with the plant's payload); require_scara_robot first.
ScaraModel<double> plant_model(const Problem& problem);
//! The SCARA model that the nominal controller assumes (controller_model payload);
//! require_scara_robot first.
ScaraModel<double> nominal_model(const Problem& problem);

}  // namespace robotune
