algo: td3
seed: 0
num_timesteps: 28544
wall_time_s: 2076.5
steps_per_s: 13.7
process_cpu_time_s: 21.5
gradient_updates: 12272
updates_per_s: 5.9
update_to_data: 0.4299
final:
  val_reward: -1596.7847019631718
  val_wk_ratio: 0.7423666591558252
  val_tire_ratio: 1.0834435554304334
  val_stop_time_s: 0.2883333333333333
  val_objective: 6.914057949823351
best:
  timesteps: 28544.0
  val_reward: -1596.7847019631718
  val_wk_ratio: 0.7423666591558252
  val_tire_ratio: 1.0834435554304334
  val_stop_time_s: 0.2883333333333333
  val_objective: 6.914057949823351
