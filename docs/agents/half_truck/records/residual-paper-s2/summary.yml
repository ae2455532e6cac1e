algo: sbx_td3
seed: 2
num_timesteps: 200000
wall_time_s: 879.8
steps_per_s: 227.3
process_cpu_time_s: 849.1
gradient_updates: 198000
updates_per_s: 225.1
update_to_data: 0.99
final:
  val_reward: -1028.857488519087
  val_wk_ratio: 0.4925271821982135
  val_tire_ratio: 1.0679050383550655
  val_stop_time_s: 0.09875000000000005
  val_objective: 36.657134796843046
best:
  timesteps: 25000.0
  val_reward: -1015.5652604577577
  val_wk_ratio: 0.495997225551148
  val_tire_ratio: 1.0569041208045313
  val_stop_time_s: 0.08958333333333339
  val_objective: 37.419005909208956
