# Benchmark problem: robust control on a model identified from data (robotune identify on
# the seed plant), which knows the payload up to the identification error.
extends: scara_seed.yaml
name: tune_robust_identified
controller:
  model: models/scara_identified.yaml
