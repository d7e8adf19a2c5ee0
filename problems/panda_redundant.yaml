# The Panda (7 joints) on a 6-D pose path (issue 13 item 9): one degree of redundancy, used
# by the CLIK's null-space motion to keep the joints away from their limits
# (`robotune run --json` reports clik.min_joint_limit_margin with and without it). The
# tool visits four poses around the home position, turning about the vertical and tilting,
# with a 2 kg payload that the controller's nominal model does not know.
name: panda_redundant

robot:
  file: ../robots/panda.yaml        # Gaz et al. 2019 (see the file)

plant:
  payload: 2.0
  payload_com: [0, 0, 0.04]
  payload_inertia: [0.002, 0.002, 0.0015]
controller_model:
  payload: 0.0

trajectory:
  task: pose
  # The IK of the first pose starts here, on a branch with the elbow swung out: along this
  # path the arm's self-motion, left alone, takes a joint 1.9 rad out of its limits (run with
  # clik.null_space: false); the null-space motion keeps every joint inside.
  q_start: [0.8, -0.3, -1.2, -1.9, 0.3, 1.8, 0.3]
  anticipation: 0.15
  duration: 4.0
  waypoints:                        # rpy: R = Rz(yaw) Ry(pitch) Rx(roll); tool z down
    - {p: [0.40, -0.15, 0.45], rpy: [pi, 0, -pi/4], t: 0.0}
    - {p: [0.50, 0.10, 0.35], rpy: [pi, pi/12, 0], t: 1.0}
    - {p: [0.35, 0.25, 0.50], rpy: [pi - pi/12, 0, pi/4], t: 2.0}
    - {p: [0.40, -0.05, 0.40], rpy: [pi, 0, -pi/4], t: 3.2}

clik:
  kp: 2500
  kd: 100
  null_space: true                  # the default for a redundant arm
  null_space_gain: 5000            # k_0: the joint-range gradient is ~1/235 per rad here
  null_space_damping: 20

controller:
  type: robust
  kp: 100
  kd: 20

cost:
  weights: 1.0             # W on the joint error [1/rad^2]
  effort_weight: 1.0e-4    # lambda on (tau / tau_max)^2, as the seed problem

identification:
  noise_tau: 0.05
  duration: 8.0
  # For `robotune excite`: the joint acceleration limits Franka publishes for the Panda
  # (Franka Control Interface documentation, robot and interface specifications) [rad/s^2].
  acceleration_limit: [15, 7.5, 10, 12.5, 15, 20, 20]
  # `robotune excite`'s budget: twice the default for 7 joints (35 free variables). On the
  # identification problem (identification/panda_identification.yaml), seeds 1,
  # 2, 3, 4, 5, 7, 11, 23, 31, it ends at condition numbers 18.1 to 22.3, 4.4 to 7.6 times
  # below the median of the random draws (seed 7: 6.53), in 18 s; 10000: 18.9 to 23.9.
  # Seeds 41 to 49: 18.2 to 24.2, 4.997 to 6.2 times.
  excite_evaluations: 20000

tuning:
  controller: robust
  optimizer: LN_BOBYQA
  max_evaluations: 80
