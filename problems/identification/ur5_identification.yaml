# The UR5 of ../ur5_pick_place.yaml set up for identification from generated data (issue 14):
# the plant carries viscous and Coulomb friction and the log a constant torque offset per
# joint (a torque or current measurement's bias), beside the 3 kg part the nominal model
# does not know; the torques are measured with sigma = 0.05 N m and the positions with
# 1e-5 rad encoders, whose derivatives come from the filter. `identify` fits F_v, one
# symmetric F_c and an offset per joint (identification.friction: coulomb).
extends: ../ur5_pick_place.yaml

robot:
  file: ../../robots/ur5.yaml          # DH table from Universal Robots' data (see the file)
  drives:
    # ASSUMPTION (Universal Robots publish no drive or friction data): the drives of
    # ur5_pick_place.yaml with Coulomb friction at the joint [N m].
    joint1: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 3.0, coulomb: 2.0}
    joint2: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 3.0, coulomb: 2.5}
    joint3: {gear_ratio: 101, rotor_inertia: 4.0e-5, armature_only: true, viscous: 2.0, coulomb: 1.5}
    joint4: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5, coulomb: 0.4}
    joint5: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5, coulomb: 0.3}
    joint6: {gear_ratio: 101, rotor_inertia: 1.0e-5, armature_only: true, viscous: 0.5, coulomb: 0.2}

identification:
  duration: 16                      # [s] of generated data
  friction: coulomb
  noise_tau: 0.05                   # torque noise sigma [N m]
  noise_q: 1.0e-5                   # encoder noise [rad]
  torque_offset: [0.8, -0.5, 0.3, 0.2, -0.1, 0.05]   # [N m], added to the logged torque
