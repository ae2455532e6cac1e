algo: td3
seed: 0
num_timesteps: 230000
wall_time_s: 1928.5
steps_per_s: 119.3
process_cpu_time_s: 1159.0
gradient_updates: 228000
updates_per_s: 118.2
update_to_data: 0.9913
final:
  val_reward: -909.2294894453918
  val_wk_ratio: 0.5590821055804208
  val_tire_ratio: 0.9426151770499093
  val_stop_time_s: 0.033125000000000016
  val_objective: 44.39179445835378
best:
  timesteps: 140000.0
  val_reward: -903.0593336202282
  val_wk_ratio: 0.5610483343665762
  val_tire_ratio: 0.9367982371640364
  val_stop_time_s: 0.032083333333333346
  val_objective: 44.781316097778095
