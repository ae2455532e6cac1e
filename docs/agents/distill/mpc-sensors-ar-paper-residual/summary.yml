selection_rule: the round with the highest mean validation objective (the paper plant,
  the benchmark's validation split); the run stopped after 1 of the recipe's 4 rounds
best_round: 0
best:
  round: 0
  beta: 1.0
  episodes: 120
  labels: 120000
  teacher_share: 1.0
  label_wall_s: 927.2
  mpc_step_p50_ms: 8.62
  mpc_step_p99_ms: 18.9
  labelling_cpu_s: 1825.4
  mixture_return: -601.408
  train_mse: 0.069787
  heldout_mse: 0.120773
  train_samples: 105000
  updates: 6180
  fit_wall_s: 81.83
  updates_per_s: 75.5
  val_objective: 37.6287
  val_objective_paper: 37.6287
  load_1min: 3.0
  wall_time_s: 1019.4
labels: 120000
wall_time_s: 1019.4
