selection_rule: the round with the highest mean validation objective (both plants,
  the benchmark's validation split)
best_round: 0
best:
  round: 0
  beta: 1.0
  episodes: 48
  labels: 24000
  teacher_share: 1.0
  label_wall_s: 2911.4
  mpc_step_p50_ms: 7.78
  mpc_step_p99_ms: 14.54
  labelling_cpu_s: 2719.7
  mixture_return: -752.687
  train_mse: 0.044374
  heldout_mse: 0.161645
  train_samples: 21500
  updates: 1260
  fit_wall_s: 16.84
  updates_per_s: 74.8
  val_objective: 21.5628
  val_objective_paper: 30.1962
  val_objective_field: 12.9294
  load_1min: 2.99
  wall_time_s: 2938.6
labels: 96000
wall_time_s: 3613.1
