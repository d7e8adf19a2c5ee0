# Benchmark problem: tune K_P, K_D of inverse-dynamics control on the nominal model (the
# plant carries the 5 kg payload it does not know), evaluated as the seed tuning problem.
extends: scara_seed.yaml
name: tune_id_nominal
tuning:
  controller: inverse-dynamics
  free:
    - {name: kp, lower: 10, upper: 5000}
    - {name: kd, lower: 1, upper: 500}
