# The Panda problem's robust tuning over 256 sampled scenarios (issue 16 item 9): payloads
# from 0 to 3 kg with their centre of mass 0 to 10 cm out along the tool axis, link masses
# ±10 %, each scenario with its own measurement noise. One evaluation of the cost runs 256
# closed loops of 4 s (with the exact gradient: 256 ceres::Jet loops); BENCHMARKS.md times it
# with `robotune tune --evaluate` in one process and under mpirun.
extends: ../problems/panda_redundant.yaml
name: panda_256_scenarios

tuning:
  aggregate: mean
  scenario_set:
    sampling: random
    samples: 256
    seed: 11
    payload: [0.0, 3.0]             # [kg]
    payload_com: {z: [0.0, 0.10]}   # [m] along the tool axis
    mass_scale: [0.9, 1.1]
