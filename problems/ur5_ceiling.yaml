# The UR5 pick-and-place of ur5_pick_place.yaml with the arm hanging from a ceiling 1 m up
# (issue 13 item 12: the base's pose and the gravity vector are problem settings). The
# waypoints are that problem's, carried into the world frame by the mount, so the joints make
# the same motion; gravity, still along the world's -z, now pulls the other way on every
# joint (the tool points up, at an overhead rack). The robust controller is tuned for the
# worst case over 8 parts drawn between 1 and 5 kg with their centre of mass 2 to 8 cm out
# along the tool axis (a generated scenario set, issue 13 item 6).
extends: ur5_pick_place.yaml
name: ur5_ceiling

robot:
  mount: {xyz: [0, 0, 1.0], rpy: [pi, 0, 0]}   # base z axis pointing down
  gravity: [0, 0, -9.81]                        # [m/s^2] in the world frame

trajectory:
  waypoints:            # ur5_pick_place.yaml's, p -> Rx(pi) p + (0, 0, 1), R -> Rx(pi) R
    - {p: [-0.55, 0.25, 0.65], rpy: [0, 0, -pi/2], t: 0.0}
    - {p: [-0.55, 0.25, 0.78], t: 0.6}
    - {p: [-0.55, 0.25, 0.65], t: 1.2}
    - {p: [-0.45, -0.25, 0.65], rpy: [-pi/12, 0, pi], t: 2.6}
    - {p: [-0.45, -0.25, 0.76], t: 3.2}

tuning:
  aggregate: worst
  max_evaluations: 60
  scenario_set:
    sampling: random
    samples: 8
    seed: 3
    payload: [1.0, 5.0]                 # [kg]
    payload_com: {z: [0.02, 0.08]}      # [m] along the tool axis; x, y stay at plant.payload_com's
