# A pick-and-place on the UR5 (issue 13 item 9): the tool, pointing down, goes from above
# the pick point down to it, up, across to the place point turning 90 degrees about the
# vertical and tilting 15 degrees, and down to it. The plant carries a 3 kg part that the
# controller's nominal model does not know. `robotune run --problem problems/ur5_pick_place.yaml`
# runs plan, CLIK on the 6-D pose task, the three control cases, identification, the closed
# loop on the identified model and the tuning of the robust controller.
name: ur5_pick_place

robot:
  file: ../robots/ur5.yaml          # DH table from Universal Robots' data (see the file)
  drives:
    # ASSUMPTION (Universal Robots publish no drive data): harmonic drives of ratio 101 with
    # small rotors (reflected armature 101^2 * Im) and viscous friction at the joint.
    joint1: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 3.0}
    joint2: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 3.0}
    joint3: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 2.0}
    joint4: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5}
    joint5: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5}
    joint6: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5}

plant:
  payload: 3.0                       # [kg] the part, unknown to the nominal model
  payload_com: [0, 0, 0.05]          # [m] in the tool (flange) frame
  payload_inertia: [0.004, 0.004, 0.003]   # [kg m^2] about its centre of mass
controller_model:
  payload: 0.0

trajectory:
  task: pose
  q_start: [0, -1.2, 1.4, -1.77, -1.57, 0]   # IK start: elbow up, wrist down
  acceleration_factor: 1.25
  anticipation: 0.15
  duration: 4.0
  waypoints:                          # rpy: R = Rz(yaw) Ry(pitch) Rx(roll); tool z down
    - {p: [-0.55, -0.25, 0.35], rpy: [pi, 0, pi/2], t: 0.0}
    - {p: [-0.55, -0.25, 0.22], t: 0.6}
    - {p: [-0.55, -0.25, 0.35], t: 1.2}
    - {p: [-0.45, 0.25, 0.35], rpy: [pi - pi/12, 0, pi], t: 2.6}
    - {p: [-0.45, 0.25, 0.24], t: 3.2}

clik:
  kp: 2500                            # [1/s^2] position and orientation
  kd: 100                             # [1/s]
  step: 0.001

controller:
  type: robust
  kp: 100
  kd: 20
  rho: 70
  eps: 0.06

simulation:
  step: 0.001
  duration: 4.0

cost:
  weights: 1.0             # W on the joint error [1/rad^2]
  effort_weight: 1.0e-4    # lambda on (tau / tau_max)^2, as the seed problem

identification:
  noise_tau: 0.05
  duration: 8.0

tuning:
  controller: robust
  optimizer: LN_BOBYQA
  max_evaluations: 80
