algo: sbx_td3
seed: 2
num_timesteps: 200000
wall_time_s: 3045.7
steps_per_s: 65.7
process_cpu_time_s: 845.9
gradient_updates: 198000
updates_per_s: 65.0
update_to_data: 0.99
final:
  val_reward: -989.9994867427386
  val_wk_ratio: 0.49155406818706204
  val_tire_ratio: 1.0242395260374473
  val_stop_time_s: 0.08625000000000005
  val_objective: 39.487196846343444
best:
  timesteps: 125000.0
  val_reward: -975.0867610005471
  val_wk_ratio: 0.5187549626742634
  val_tire_ratio: 0.9882140502324606
  val_stop_time_s: 0.07541666666666672
  val_objective: 40.56044789048297
