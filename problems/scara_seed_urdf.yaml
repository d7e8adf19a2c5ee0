# The seed SCARA given as a robot file (issue 12 item 3): the links of
# robots/scara_seed.urdf and the seed's motors as drive data, which a URDF cannot hold.
# The values are those of problems/scara_seed.yaml's robot section (spec §2): gear ratios
# kr, rotor inertias Im, rotor viscous friction Fm seen at the joint as kr^2 Fm; the full
# rotor model of spec §4 (armature_only: false: each rotor sits on the previous link, with
# its coupling terms). `robotune model --problem problems/scara_seed_urdf.yaml --q ...`
# prints pose, J, Jdot_qd, B, C, g, F, n and tau of this chain with the 5 kg payload on the
# tool frame; its B, C, g, F and tau are the seed's ScaraModel's (test
# CliModelProblemRobotFile.SeedUrdfWithDrivesIsScaraModel); `ik --x` solves it numerically.
# `run`, `plan`, `clik`, `simulate`, `identify`, `tune` need waypoints (scara_seed_chain.yaml).
name: scara_seed_urdf

robot:
  file: ../robots/scara_seed.urdf   # relative to this file
  drives:                           # by joint name; each value overrides the robot file's
    joint1: {gear_ratio: 1, rotor_inertia: 1.0e-4, armature_only: false, viscous: 1.0e-4}
    joint2: {gear_ratio: 1, rotor_inertia: 1.0e-4, armature_only: false, viscous: 1.0e-4}
    joint3: {gear_ratio: 50, rotor_inertia: 0.01, armature_only: false, viscous: 25}   # 50^2 * 0.01 [N s/m]
    joint4: {gear_ratio: 20, rotor_inertia: 0.005, armature_only: false, viscous: 2}   # 20^2 * 0.005 [N m s/rad]

plant:
  payload: 5.0               # [kg] point mass on the tool frame (`model` uses it unless --payload)
