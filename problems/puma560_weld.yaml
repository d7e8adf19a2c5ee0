# The Puma 560 (Corke's parameter set; two links are not physical bodies as published and
# load with a warning) moving a 1.5 kg torch through a seam of four poses, position and
# orientation, that the nominal model does not know. Issue 13 item 9.
name: puma560_weld

robot:
  file: ../robots/puma560.yaml

plant:
  payload: 1.5
  payload_com: [0, 0, 0.08]
  payload_inertia: [0.003, 0.003, 0.001]
controller_model:
  payload: 0.0

trajectory:
  task: pose
  q_start: [0, 0.5, -2.5, 0, 0.4, 0]
  anticipation: 0.15
  duration: 4.0
  waypoints:
    - {p: [0.70, -0.15, 0.05], t: 0.0}
    - {p: [0.65, 0.05, 0.00], t: 1.2}
    - {p: [0.55, 0.20, 0.10], t: 2.4}
    - {p: [0.60, -0.05, 0.15], t: 3.4}

controller:
  type: robust
  kp: 100
  kd: 20

cost:
  weights: 1.0             # W on the joint error [1/rad^2]
  effort_weight: 1.0e-4    # lambda on (tau / tau_max)^2, as the seed problem

identification:
  noise_tau: 0.05

tuning:
  controller: robust
  optimizer: LN_BOBYQA
  max_evaluations: 80
