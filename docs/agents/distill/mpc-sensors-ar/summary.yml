selection_rule: the round with the highest mean validation objective (both plants,
  the benchmark's validation split)
best_round: 1
best:
  round: 1
  beta: 0.5
  episodes: 160
  labels: 160000
  teacher_share: 0.503
  label_wall_s: 321.7
  mpc_step_p50_ms: 6.16
  mpc_step_p99_ms: 8.4
  labelling_cpu_s: 634.8
  mixture_return: -691.041
  train_mse: 0.035047
  heldout_mse: 0.03889
  train_samples: 150000
  updates: 8790
  fit_wall_s: 37.36
  updates_per_s: 235.3
  val_objective: 43.9834
  val_objective_paper: 45.5411
  val_objective_field: 42.4258
  load_1min: 2.1
  wall_time_s: 698.6
labels: 320000
wall_time_s: 1385.2
