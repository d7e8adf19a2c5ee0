# Benchmark problem: the seed robust tuning with sensors three times noisier.
extends: scara_seed.yaml
name: tune_robust_noisy
tuning:
  evaluation:
    noise_q: 3.0e-4          # [rad, m]
    noise_qd: 9.0e-4         # [rad/s, m/s]
