# Puma 560, the parameter set of Corke's Robotics Toolbox.
# Source: P. Corke and B. Armstrong-Hélouvry, "A search for consensus among model
# parameters reported for the PUMA 560 robot", ICRA 1994; the same values as the toolbox's
# MATLAB mdl_puma560.m and Python models/DH/Puma560.py (transcribed in
# ../shared/spec/robots.md). Standard DH, θ_i = q_i, base at the shoulder (d1 = 0, the
# MATLAB model; the Python model raises the base by 0.67183 m).
# Toolbox conventions kept: the motor adds G² Jm on B's diagonal only (motors: armature);
# friction is motor-side, B (viscous) and Tc (Coulomb, for q̇ > 0 and q̇ < 0), referred to
# the link as G² B and |G| Tc; gravity 9.81 along −z. Joint limits of the MATLAB model.
# Not physically consistent, as published: link 1 has zero mass but an inertia and link 3
# breaks the triangle inequality (Ixx + Izz < Iyy); both load with a warning.
name: puma560
convention: standard
gravity: [0, 0, -9.81]
motors: armature
links:
  - name: link1
    a: 0
    alpha: pi/2
    d: 0
    limits: {lower: -160*pi/180, upper: 160*pi/180}
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0.35, 0, 0, 0, 0]
    motor: {gear_ratio: -62.6111, rotor_inertia: 200e-6, viscous: 1.48e-3, coulomb: [0.395, -0.435]}
  - name: link2
    a: 0.4318
    alpha: 0
    d: 0
    limits: {lower: -45*pi/180, upper: 225*pi/180}
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: [0.13, 0.524, 0.539, 0, 0, 0]
    motor: {gear_ratio: 107.815, rotor_inertia: 200e-6, viscous: 0.817e-3, coulomb: [0.126, -0.071]}
  - name: link3
    a: 0.0203
    alpha: -pi/2
    d: 0.15005
    limits: {lower: -225*pi/180, upper: 45*pi/180}
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: [0.066, 0.086, 0.0125, 0, 0, 0]
    motor: {gear_ratio: -53.7063, rotor_inertia: 200e-6, viscous: 1.38e-3, coulomb: [0.132, -0.105]}
  - name: link4
    a: 0
    alpha: pi/2
    d: 0.4318
    limits: {lower: -110*pi/180, upper: 170*pi/180}
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: [1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0]
    motor: {gear_ratio: 76.0364, rotor_inertia: 33e-6, viscous: 71.2e-6, coulomb: [11.2e-3, -16.9e-3]}
  - name: link5
    a: 0
    alpha: -pi/2
    d: 0
    limits: {lower: -100*pi/180, upper: 100*pi/180}
    mass: 0.34
    com: [0, 0, 0]
    inertia: [0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0]
    motor: {gear_ratio: 71.923, rotor_inertia: 33e-6, viscous: 82.6e-6, coulomb: [9.26e-3, -14.5e-3]}
  - name: link6
    a: 0
    alpha: 0
    d: 0
    limits: {lower: -266*pi/180, upper: 266*pi/180}
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: [0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0]
    motor: {gear_ratio: 76.686, rotor_inertia: 33e-6, viscous: 36.7e-6, coulomb: [3.96e-3, -10.5e-3]}
