# Universal Robots UR5 (CB3) as a standard DH table: the robot of robots/ur5.urdf.
# Source: Universal Robots, "DH Parameters for calculations of kinematics and dynamics"
# (standard DH, centres of mass in the DH link frames), transcribed in
# ../shared/spec/robots.md: d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823] m,
# a = [0, -0.425, -0.39225, 0, 0, 0] m, alpha = [pi/2, 0, 0, pi/2, -pi/2, 0], theta_i = q_i;
# masses 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg (robots.md; another UR description gives
# 2.33 kg for the forearm); effort limits 150, 150, 150, 28, 28, 28 N m.
# Velocity limits pi rad/s (the UR5 CB3 data sheet) and position limits +-2 pi, as in
# robots/ur5.urdf.
#
# ASSUMPTION, the same as robots/ur5.urdf's (Universal Robots publish no UR5 inertia
# tensors): the centres of mass are the UR5e's of robots.md's table (the same DH page) and
# the inertia tensors about them are the UR5e's, from Universal Robots' ROS 2 description
# (config/ur5e/physical_parameters.yaml, BSD-3). That file gives them in inertial frames
# rotated from its ROS link frames by roll = pi/2, 0, 0, pi/2, -pi/2, 0; composing those
# rotations with its joint origins, each inertial frame has the axes of DH frame i, so the
# tensors are written here as they are published, in DH frame i (the URDF's choice, which
# robots.md's data thus support). Inertia order: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], kg m^2.
#
# Frames: the base is DH frame 0 (robots/ur5.urdf's base_link; Universal Robots' ROS
# base_link is turned by pi about z from it), and the last DH frame is the flange
# (the URDF's tool0). No motor or friction data: they come from the problem file.
name: ur5
convention: standard
gravity: [0, 0, -9.81]
links:
  - name: shoulder_link
    a: 0
    alpha: pi/2
    d: 0.089159
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 150}
    mass: 3.7
    com: [0, -0.02561, 0.00193]
    inertia: [0.0070021, 0.00648091, 0.00657286, 7.3e-07, -1.053e-05, 0.00049994]
  - name: upper_arm_link
    a: -0.425
    alpha: 0
    d: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 150}
    mass: 8.393
    com: [0.2125, 0, 0.11336]
    inertia: [0.01505885, 0.33388086, 0.33247207, -5.4e-05, 5.63e-06, -1.81e-06]
  - name: forearm_link
    a: -0.39225
    alpha: 0
    d: 0
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 150}
    mass: 2.275
    com: [0.15, 0, 0.0265]
    inertia: [0.00399632, 0.07879254, 0.0784851, -1.365e-05, 0.00137272, -6.6e-06]
  - name: wrist_1_link
    a: 0
    alpha: pi/2
    d: 0.10915
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 28}
    mass: 1.219
    com: [0, -0.0018, 0.01634]
    inertia: [0.00165491, 0.00135962, 0.00126279, -2.82e-06, -4.38e-06, 0.00010157]
  - name: wrist_2_link
    a: 0
    alpha: -pi/2
    d: 0.09465
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 28}
    mass: 1.219
    com: [0, 0.0018, 0.01634]
    inertia: [0.00135617, 0.00127827, 0.00096614, -2.74e-06, 4.44e-06, -5.048e-05]
  - name: wrist_3_link
    a: 0
    alpha: 0
    d: 0.0823
    limits: {lower: -2*pi, upper: 2*pi, velocity: pi, effort: 28}
    mass: 0.1879
    com: [0, 0, -0.001159]
    inertia: [0.00018694, 0.00018908, 0.00025756, 6e-08, -1.7e-07, -9.2e-07]
