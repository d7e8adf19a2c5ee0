problem: "<seeLN_BOBYQˆ"
baseline_cost: 1.5
tuned_cost: 0.5
gains:
  kp: [100, 100, 100, 100]
  kd: [20, 20, 20, 20]
  rho: 1
  eps: 0.1
  p_scale: 1
