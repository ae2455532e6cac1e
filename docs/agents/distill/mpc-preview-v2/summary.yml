selection_rule: the round with the highest mean validation objective (both plants,
  the benchmark's validation split)
best_round: 3
best:
  round: 3
  beta: 0.0
  episodes: 352
  labels: 352000
  teacher_share: 0.0
  label_wall_s: 335.8
  mpc_step_p50_ms: 5.42
  mpc_step_p99_ms: 10.14
  labelling_cpu_s: 655.6
  mixture_return: -765.428
  train_mse: 0.03884
  heldout_mse: 0.045002
  train_samples: 325000
  updates: 19050
  fit_wall_s: 59.44
  updates_per_s: 320.5
  val_objective: 44.1642
  val_objective_paper: 49.583
  val_objective_field: 38.7453
  load_1min: 3.0
  wall_time_s: 1885.6
labels: 352000
wall_time_s: 1885.6
step_us:
  p50: 67.94
  p99: 119.03
  max: 735.07
  n: 3000
