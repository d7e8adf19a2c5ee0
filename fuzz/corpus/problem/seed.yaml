# The seed problem: the 4-DOF SCARA of spec §2 carrying a 5 kg payload along the
# via-point path of spec §5. SI units throughout (m, rad, kg, s, N, N m).
# Numbers may be written as expressions of pi, e.g. -pi/2.
name: scara_seed

robot:
  type: scara                # robot model type
  parameters:
    d0: 1.0                  # [m] height of the arm plane above the base frame origin
    a1: 0.5                  # [m] length of link 1
    a2: 0.5                  # [m] length of link 2
    l1: 0.25                 # [m] distance of link 1's centre of mass from joint 1
    l2: 0.25                 # [m] distance of link 2's centre of mass from joint 2
    ml1: 25.0                # [kg] mass of link 1
    ml2: 25.0                # [kg] mass of link 2
    ml3: 10.0                # [kg] mass of link 3 (the vertical quill)
    ml4: 0.0                 # [kg] mass of link 4 without payload
    Il1: 5.0                 # [kg m^2] inertia of link 1 about the vertical through its CoM
    Il2: 5.0                 # [kg m^2] inertia of link 2 about the vertical through its CoM
    Il4: 1.0                 # [kg m^2] inertia of link 4 about its axis
    kr1: 1.0                 # [-] gear ratio of joint 1
    kr2: 1.0                 # [-] gear ratio of joint 2
    kr3: 50.0                # [rad/m] gear ratio of the ball screw of joint 3
    kr4: 20.0                # [-] gear ratio of joint 4
    Im1: 1.0e-4              # [kg m^2] rotor inertia of motor 1
    Im2: 1.0e-4              # [kg m^2] rotor inertia of motor 2
    Im3: 0.01                # [kg m^2] rotor inertia of motor 3
    Im4: 0.005               # [kg m^2] rotor inertia of motor 4
    Fm1: 1.0e-4              # [N m s/rad] viscous friction of rotor 1
    Fm2: 1.0e-4              # [N m s/rad] viscous friction of rotor 2
    Fm3: 0.01                # [N m s/rad] viscous friction of rotor 3
    Fm4: 0.005               # [N m s/rad] viscous friction of rotor 4
    g0: 9.81                 # [m/s^2] gravity along -z
  joint_limits:
    lower: [-pi/2, -pi/2, 0.25, -2*pi]   # [rad, rad, m, rad]
    upper: [pi/2, pi/4, 1.0, 2*pi]       # [rad, rad, m, rad]
  effort_limits: [100, 60, 700, 10]      # [N m, N m, N, N m] tau_max

plant:
  payload: 5.0               # [kg] point mass the simulated robot carries at the end effector

controller_model:
  payload: 0.0               # [kg] payload the nominal controller model assumes (it does not know it)

trajectory:
  space: operational         # waypoints in [px, py, pz] (phi held at 0)
  acceleration_factor: 1.25  # [-] k in a = 4 k L / T^2 (a = 5 L / T^2)
  anticipation: 0.2          # [s] delta t of every transition
  duration: 4.0              # [s] end of the run
  sample_step: 0.001         # [s] step of plan.csv and clik.csv
  waypoints:
    - {p: [0.0, -0.8, 0.0], t: 0.0, phi: 0.0}
    - {p: [0.0, -0.8, 0.5], t: 0.6}
    - {p: [0.5, -0.6, 0.5], t: 2.0}
    - {p: [0.8, 0.0, 0.5], t: 3.4}
    - {p: [0.8, 0.0, 0.0], t: 4.0}

clik:
  order: 2                   # second order, with J_A-dot feedback
  method: inverse            # first order only: inverse or transpose
  gain: 500                  # [1/s] first-order K
  kp: 2500                   # [1/s^2] second-order K_P
  kd: 100                    # [1/s] second-order K_D
  step: 0.001                # [s] integration step
  singularity_threshold: 0.05  # [-] damped least squares below this |sin theta2|
  damping: 1.0e-4            # [-] largest damping factor lambda^2

controller:
  type: robust               # pd-gravity, inverse-dynamics or robust
  kp: 100                    # [1/s^2] K_P (omega_n = 10 rad/s)
  kd: 20                     # [1/s] K_D (zeta = 1)
  rho: 70                    # robust term amplitude
  eps: 0.06                  # boundary-layer width
  p_scale: 1.0               # P = p_scale * I in H^T Q + Q H = -P
  model: nominal             # nominal, exact, or an identified model file
  setpoints: clik            # clik (second-order CLIK) or ik (exact inverse kinematics)
  sample_period: 0.0         # [s] 0 = continuous controller

simulation:
  integrator: rk4            # rk4 (fixed step) or dopri5 (adaptive reference)
  step: 0.001                # [s]
  duration: 4.0              # [s]
  saturate: true             # clamp tau to effort_limits
  # The nominal model ignores the payload, so the quill sags about 14 mm at the end,
  # where d3 = 1 m is its upper limit: record that excursion rather than stop.
  on_joint_limit: record

cost:
  weights: 1.0               # W = diag(weights) on the joint error [1/rad^2, 1/m^2]
  effort_weight: 1.0e-4      # lambda: a run at full effort costs as much as a 10 mrad RMS error
  chattering_weight: 0.0     # mu on the torque total variation

# Gain tuning of the robust controller on the nominal model (the plant carries the payload
# it does not know). The evaluation is made realistic so that high gains pay: a controller
# sampled at 500 Hz (zero-order hold), encoder and tachometer noise, and the effort and
# chattering terms of the cost. robotune simulate --gains evaluates exactly this.
tuning:
  controller: robust
  optimizer: LN_BOBYQA
  max_evaluations: 400       # simulations per start
  free:                      # log-scale bounds around the baseline gains
    - {name: kp, lower: 10, upper: 5000}     # [1/s^2] one per joint
    - {name: kd, lower: 1, upper: 500}       # [1/s] one per joint
    - {name: rho, lower: 1, upper: 1000}
    - {name: eps, lower: 0.001, upper: 10}
  aggregate: mean
  constraint: penalty        # peak |u| <= tau_max as a penalty (or: inequality)
  penalty_weight: 1.0
  gradient: exact            # ceres::Jet through the whole simulation
  evaluation:
    sample_period: 0.002     # [s] controller period
    noise_q: 1.0e-4          # [rad, m] std dev of the measured q
    noise_qd: 3.0e-4         # [rad/s, m/s] std dev of the measured q-dot
    effort_weight: 1.0e-4
    chattering_weight: 3.0e-6
