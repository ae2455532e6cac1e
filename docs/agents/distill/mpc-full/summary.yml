selection_rule: the round with the highest mean validation objective (both plants,
  the benchmark's validation split)
best_round: 3
best:
  round: 3
  beta: 0.0
  episodes: 352
  labels: 352000
  teacher_share: 0.0
  label_wall_s: 364.1
  mpc_step_p50_ms: 6.06
  mpc_step_p99_ms: 7.73
  labelling_cpu_s: 713.7
  mixture_return: -683.086
  train_mse: 0.050515
  heldout_mse: 0.04604
  train_samples: 325000
  updates: 19050
  fit_wall_s: 62.68
  updates_per_s: 303.9
  val_objective: 48.2263
  val_objective_paper: 51.1146
  val_objective_field: 45.3379
  load_1min: 1.93
  wall_time_s: 2416.1
labels: 352000
wall_time_s: 2416.1
step_us:
  p50: 59.97
  p99: 145.14
  max: 731.1
  n: 3000
