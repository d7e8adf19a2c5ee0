# Benchmark problem where robustness pays (issue 13 item 9): the plant carries a payload
# anywhere from 0 to 12 kg and link masses 15 % off, which the controller's nominal model
# does not know; the cost is the worst case over a generated grid of those plants, with the
# seed tuning's sampled control (2 ms), sensor noise and effort limits, and K_P, K_D held
# within the drives' bandwidth (omega_n <= 20 rad/s). Inverse dynamics must then cover the
# payload range with gains it cannot raise; the robust term covers it with rho.
# problems/tune_id_pays.yaml tunes inverse dynamics on the same cost: measured here with
# BOBYQA, 1.68e-4 (robust) against 1.90e-4 (inverse dynamics), both from the seed's gains.
extends: scara_seed.yaml
name: tune_robust_pays
tuning:
  controller: robust
  aggregate: worst
  free:
    - {name: kp, lower: 10, upper: 400}     # [1/s^2] the drives' bandwidth: omega_n <= 20 rad/s
    - {name: kd, lower: 1, upper: 40}       # [1/s]
    - {name: rho, lower: 1, upper: 5000}
    - {name: eps, lower: 0.001, upper: 10}
  scenario_set:
    sampling: grid
    payload: [0.0, 12.0]     # [kg], 4 values
    mass_scale: [0.85, 1.15] # 4 values
    points: 4
