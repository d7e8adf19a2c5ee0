# robotune model file: the controller model of a robot given as a file (two joints, with Coulomb friction and widths).
robot: serial_chain
robot_file: "robots/two_link.urdf"
joints: ["joint1", "joint2"]
kinematics:
  - {type: revolute, axis: [0, 0, 1], xyz: [0, 0, 0], quaternion: [1, 0, 0, 0]}
  - {type: revolute, axis: [0, 0, 1], xyz: [0.5, 0, 0], quaternion: [1, 0, 0, 0]}
coulomb_width: [0.001, 0.2]  # joint 2 differs from the expected default: a mismatch
parameters:
  "m1": 2.5
  "mx1": 0.25
  "my1": 0
  "mz1": 0
  "Ixx1": 0.01
  "Ixy1": 0
  "Ixz1": 0
  "Iyy1": 0.05
  "Iyz1": 0
  "Izz1": 0.05
  "m2": 1.5
  "mx2": 0.15
  "my2": 0
  "mz2": 0
  "Ixx2": 0.005
  "Ixy2": 0
  "Ixz2": 0
  "Iyy2": 0.02
  "Iyz2": 0
  "Izz2": 0.02
  "Im1": 0.001
  "Im2": 0.001
  "Fv1": 0.5
  "Fv2": 0.5
  "Fc+1": 0
  "Fc+2": 0.3
  "Fc-1": 0
  "Fc-2": 0.25
base_parameters:
  - {name: "Izz1 + Izz2", estimate: 0.07, std_dev: 0.001}
