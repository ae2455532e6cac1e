algo: sbx_td3
seed: 2
num_timesteps: 145368
wall_time_s: 2303.2
steps_per_s: 63.1
process_cpu_time_s: 24.6
gradient_updates: 143368
updates_per_s: 62.2
update_to_data: 0.9862
final:
  val_reward: -1059.7257000973088
  val_wk_ratio: 0.7086055868577619
  val_tire_ratio: 0.9443158403318511
  val_stop_time_s: 0.010416666666666666
  val_objective: 33.87960615621344
best:
  timesteps: 125000.0
  val_reward: -1059.7257000973088
  val_wk_ratio: 0.7086055868577619
  val_tire_ratio: 0.9443158403318511
  val_stop_time_s: 0.010416666666666666
  val_objective: 33.87960615621344
