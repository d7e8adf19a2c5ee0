# Franka Emika Panda as a modified (Craig) DH table: the robot of robots/panda.urdf.
# Source: C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic
# Identification of the Franka Emika Panda Robot With Retrieval of Feasible Parameters Using
# Penalty-Based Optimization", IEEE RA-L 4(4), 2019, supplementary material, Tables VIII-IX
# (feasible parameters), transcribed in ../shared/spec/robots.md.
# Kinematics: row i is Rx(alpha) Tx(a) Rz(theta + q_i) Tz(d), theta = 0:
# a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088] m, d = [0.333, 0, 0.316, 0, 0.384, 0, 0] m,
# alpha = [0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2]; the flange (the URDF's panda_link8) is
# the tool, 0.107 m along the last z axis. The base is the URDF's panda_link0.
# Dynamics: mass, centre of mass in the MDH link frame i, inertia about the centre of mass in
# that frame, order [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] kg m^2. c1z is not identifiable;
# -0.04762 m is the common choice, used here (and in the URDF).
# Limits: position and effort as published by Franka (robots.md); velocity 2.175 rad/s
# (joints 1-4) and 2.61 rad/s (joints 5-7), Franka's data sheet, as in the URDF.
# The paper's joint friction (Table I) is a sigmoid; it is not written here (this file's
# problems keep a frictionless arm), but problems/identification/panda_identification.yaml
# gives it as drives (asymmetric Coulomb pairs with per-joint widths, within 0.0075 N m of
# the sigmoid). No motor data either (they belong to the problem file).
name: panda
convention: modified
gravity: [0, 0, -9.81]
tool: {xyz: [0, 0, 0.107]}
links:
  - name: panda_link1
    a: 0
    alpha: 0
    d: 0.333
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
    mass: 4.970684
    com: [3.875e-3, 2.081e-3, -0.04762]
    inertia: [7.0337e-1, 7.0661e-1, 9.1170e-3, -1.3900e-4, 6.7720e-3, 1.9169e-2]
  - name: panda_link2
    a: 0
    alpha: -pi/2
    d: 0
    limits: {lower: -1.7628, upper: 1.7628, velocity: 2.175, effort: 87}
    mass: 0.646926
    com: [-3.141e-3, -2.872e-2, 3.495e-3]
    inertia: [7.9620e-3, 2.8110e-2, 2.5995e-2, -3.9250e-3, 1.0254e-2, 7.0400e-4]
  - name: panda_link3
    a: 0
    alpha: pi/2
    d: 0.316
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, effort: 87}
    mass: 3.228604
    com: [2.7518e-2, 3.9252e-2, -6.6502e-2]
    inertia: [3.7242e-2, 3.6155e-2, 1.0830e-2, -4.7610e-3, -1.1396e-2, -1.2805e-2]
  - name: panda_link4
    a: 0.0825
    alpha: pi/2
    d: 0
    limits: {lower: -3.0718, upper: -0.0698, velocity: 2.175, effort: 87}
    mass: 3.587895
    com: [-5.317e-2, 1.04419e-1, 2.7454e-2]
    inertia: [2.5853e-2, 1.9552e-2, 2.8323e-2, 7.7960e-3, -1.3320e-3, 8.6410e-3]
  - name: panda_link5
    a: -0.0825
    alpha: -pi/2
    d: 0.384
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, effort: 12}
    mass: 1.225946
    com: [-1.1953e-2, 4.1065e-2, -3.8437e-2]
    inertia: [3.5549e-2, 2.9474e-2, 8.6270e-3, -2.1170e-3, -4.0370e-3, 2.2900e-4]
  - name: panda_link6
    a: 0
    alpha: pi/2
    d: 0
    limits: {lower: -0.0175, upper: 3.7525, velocity: 2.61, effort: 12}
    mass: 1.666555
    com: [6.0149e-2, -1.4117e-2, -1.0517e-2]
    inertia: [1.9640e-3, 4.3540e-3, 5.4330e-3, 1.0900e-4, -1.1580e-3, 3.4100e-4]
  - name: panda_link7
    a: 0.088
    alpha: pi/2
    d: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, effort: 12}
    mass: 0.735522
    com: [1.0517e-2, -4.252e-3, 6.1597e-2]
    inertia: [1.2516e-2, 1.0027e-2, 4.8150e-3, -4.2800e-4, -1.1960e-3, -7.4100e-4]
