selection_rule: the round with the highest mean validation objective (both plants,
  the benchmark's validation split)
best_round: 3
best:
  round: 3
  beta: 0.0
  episodes: 160
  labels: 160000
  teacher_share: 0.0
  label_wall_s: 912.6
  mpc_step_p50_ms: 34.71
  mpc_step_p99_ms: 50.26
  labelling_cpu_s: 1803.2
  mixture_return: -900.922
  train_mse: 0.054716
  heldout_mse: 0.176976
  train_samples: 149000
  updates: 8760
  fit_wall_s: 26.11
  updates_per_s: 335.5
  val_objective: 45.0461
  val_objective_paper: 51.1264
  val_objective_field: 38.9658
  load_1min: .nan
  wall_time_s: 3661.8
labels: 160000
wall_time_s: 3661.8
step_us:
  p50: 101.86
  p99: 157.55
  max: 227.27
  n: 3000
