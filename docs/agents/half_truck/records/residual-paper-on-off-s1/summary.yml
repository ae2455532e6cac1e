algo: sbx_td3
seed: 1
num_timesteps: 200000
wall_time_s: 955.9
steps_per_s: 209.2
process_cpu_time_s: 646.5
gradient_updates: 198000
updates_per_s: 207.1
update_to_data: 0.99
final:
  val_reward: -943.9477634374122
  val_wk_ratio: 0.5684498527761038
  val_tire_ratio: 0.9762808719494025
  val_stop_time_s: 0.07500000000000005
  val_objective: 43.21784963262883
best:
  timesteps: 125000.0
  val_reward: -920.6465450685761
  val_wk_ratio: 0.5642013284771212
  val_tire_ratio: 0.9575617353097297
  val_stop_time_s: 0.0654166666666667
  val_objective: 44.529207460529705
