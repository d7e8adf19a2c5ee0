# Benchmark problem: inverse-dynamics control tuned (K_P, K_D per joint, within the same
# bandwidth) on the cost of problems/tune_robust_pays.yaml: the worst case over payloads
# from 0 to 12 kg and link masses 15 % off that the nominal model does not know.
extends: tune_robust_pays.yaml
name: tune_id_pays
tuning:
  controller: inverse-dynamics
  free:
    - {name: kp, lower: 10, upper: 400}
    - {name: kd, lower: 1, upper: 40}
