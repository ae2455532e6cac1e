algo: sbx_td3
seed: 2
num_timesteps: 200000
wall_time_s: 974.8
steps_per_s: 205.2
process_cpu_time_s: 650.5
gradient_updates: 198000
updates_per_s: 203.1
update_to_data: 0.99
final:
  val_reward: -955.7215715790095
  val_wk_ratio: 0.6001664149092218
  val_tire_ratio: 0.981400289873645
  val_stop_time_s: 0.06250000000000004
  val_objective: 42.09633502840347
best:
  timesteps: 125000.0
  val_reward: -937.9159382285119
  val_wk_ratio: 0.5736946161911681
  val_tire_ratio: 0.9975296729798266
  val_stop_time_s: 0.0579166666666667
  val_objective: 43.068181128506616
