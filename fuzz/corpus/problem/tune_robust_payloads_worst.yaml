# Benchmark problem: robust control tuned for the worst case over payloads 0 to 5 kg and a
# 10 % error in the link masses and inertias.
extends: scara_seed.yaml
name: tune_robust_payloads_worst
tuning:
  aggregate: worst
  scenarios:
    - {payload: 0.0, noise_seed: 21}
    - {payload: 5.0, noise_seed: 22}
    - {payload: 5.0, mass_scale: 1.1, noise_seed: 23}
