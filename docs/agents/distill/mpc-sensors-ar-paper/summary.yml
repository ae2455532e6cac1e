selection_rule: the round with the highest mean validation objective (the paper plant,
  the benchmark's validation split)
best_round: 2
best:
  round: 2
  beta: 0.25
  episodes: 360
  labels: 360000
  teacher_share: 0.2526
  label_wall_s: 797.2
  mpc_step_p50_ms: 8.46
  mpc_step_p99_ms: 19.18
  labelling_cpu_s: 1558.9
  mixture_return: -594.515
  train_mse: 0.046243
  heldout_mse: 0.0501
  train_samples: 326000
  updates: 19110
  fit_wall_s: 58.69
  updates_per_s: 325.6
  val_objective: 47.1424
  val_objective_paper: 47.1424
  load_1min: 3.96
  wall_time_s: 3095.4
labels: 480000
wall_time_s: 3484.0
