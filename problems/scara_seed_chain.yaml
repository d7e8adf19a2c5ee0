# The seed problem with its robot given as the SCARA chain file (issue 13's regression
# guard): robots/scara_seed.urdf with the seed's motors as drives (as in
# problems/scara_seed_urdf.yaml), every other section the seed's, and the task position_yaw
# (x, y, z and the yaw phi of the SCARA's task). `robotune run --problem
# problems/scara_seed_chain.yaml` runs the chain pipeline; its three control cases print the
# max |q~| of `robotune run` on the seed to 1e-9 (test ChainRun.SeedAsAChainFile...).
# Identification and tuning differ by design: the chain's excitation, numerical base
# parameters and derivative-free tuning of kp, kd, rho, eps are not the SCARA's.
extends: <seed>
name: scara_seed_chain

robot:
  file: ../robots/scara_seed.urdf
  drives:
    joint1: {gear_ratio: 1, rotor_inertia: 1.0e-4, armature_only: false, viscous: 1.0e-4}
    joint2: {gear_ratio: 1, rotor_inertia: 1.0e-4, armature_only: false, viscous: 1.0e-4}
    joint3: {gear_ratio: 50, rotor_inertia: 0.01, armature_only: false, viscous: 25}   # 50^2 * 0.01 [N s/m]
    joint4: {gear_ratio: 20, rotor_inertia: 0.005, armature_only: false, viscous: 2}   # 20^2 * 0.005 [N m s/rad]

plant:
  payload: 5.0

trajectory:
  task: position_yaw
  q_start: [-0.93, -1.29, 1.0, 2.21]   # the seed's elbow branch at its first waypoint

clik:
  # The chain's threshold is on the smallest singular value of the task Jacobian (the
  # seed's 0.05 is on |sin theta2|); the seed's path stays far from both.
  singularity_threshold: 1.0e-3
