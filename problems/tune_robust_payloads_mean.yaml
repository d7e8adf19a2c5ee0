# Benchmark problem: robust control tuned for payloads from 0 to 5 kg (the controller's
# nominal model assumes none), the mean cost over the scenario set.
extends: scara_seed.yaml
name: tune_robust_payloads_mean
tuning:
  aggregate: mean
  scenarios:
    - {payload: 0.0, noise_seed: 11}
    - {payload: 2.5, noise_seed: 12}
    - {payload: 5.0, noise_seed: 13}
