# The seed SCARA as a standard DH table with its motors.
# Source: ../shared/spec/scara-seed.md §1–2 (the values of problems/scara_seed.yaml's
# robot section): d0 = 1, a1 = a2 = 0.5, l1 = l2 = 0.25, ml = 25, 25, 10, 0 kg,
# Il = 5, 5, 0, 1 kg m², kr = 1, 1, 50 rad/m, 20, Im = Fm = 1e-4, 1e-4, 0.01, 0.005.
# Joints 1, 2, 4 turn about +z; joint 3 moves the end effector down (pz = d0 − d3): the
# row of joint 2 flips z (alpha = pi) so that joint 3 moves along −z, and the row of
# joint 3 flips it back so that joint 4 turns about +z (spec §1). Rotor i sits on link
# i−1 and turns about joint i's axis (rotor 3 about −z): the full rotor model, spec §4.
# Friction is the rotors' viscous friction Fm, seen at the joints as kr² Fm.
# Links 1 and 2 are planar links: only the vertical moment Il enters their dynamics; the
# two horizontal moments are set equal to it so that each is a physical body. Link 3 is
# the seed's point mass (Il3 = 0) and link 4 has inertia but no mass (ml4 = 0, Il4 = 1):
# both load with a warning that they are not bodies, which is what the seed says.
# The payload (5 kg, on the joint-4 axis) is the problem file's, not the robot's.
name: scara_seed
convention: standard
gravity: [0, 0, -9.81]
motors: full
links:
  - name: link1
    joint: revolute
    a: 0.5
    alpha: 0
    d: 1.0
    theta: 0
    limits: {lower: -pi/2, upper: pi/2, effort: 100}
    mass: 25
    com: [-0.25, 0, 0]          # l1 = 0.25 from joint 1, i.e. a1 − l1 behind DH frame 1
    inertia: [5, 5, 5, 0, 0, 0]
    motor: {gear_ratio: 1, rotor_inertia: 1.0e-4, viscous: 1.0e-4}
  - name: link2
    joint: revolute
    a: 0.5
    alpha: pi
    d: 0
    theta: 0
    limits: {lower: -pi/2, upper: pi/4, effort: 60}
    mass: 25
    com: [-0.25, 0, 0]
    inertia: [5, 5, 5, 0, 0, 0]
    motor: {gear_ratio: 1, rotor_inertia: 1.0e-4, viscous: 1.0e-4}
  - name: link3
    joint: prismatic
    a: 0
    alpha: pi
    d: 0
    theta: 0
    limits: {lower: 0.25, upper: 1.0, effort: 700}
    mass: 10
    com: [0, 0, 0]
    inertia: [0, 0, 0, 0, 0, 0]
    motor: {gear_ratio: 50, rotor_inertia: 0.01, viscous: 0.01}
  - name: link4
    joint: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    limits: {lower: -2*pi, upper: 2*pi, effort: 10}
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0, 1, 0, 0, 0]
    motor: {gear_ratio: 20, rotor_inertia: 0.005, viscous: 0.005}
