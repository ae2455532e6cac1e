algo: sbx_td3
seed: 1
num_timesteps: 146200
wall_time_s: 2296.6
steps_per_s: 63.7
process_cpu_time_s: 24.6
gradient_updates: 144200
updates_per_s: 62.8
update_to_data: 0.9863
final:
  val_reward: -1089.9333599358895
  val_wk_ratio: 0.702170888201682
  val_tire_ratio: 0.9817414483551207
  val_stop_time_s: 0.026250000000000006
  val_objective: 32.2153286376495
best:
  timesteps: 75000.0
  val_reward: -1031.0038222454405
  val_wk_ratio: 0.7036839917684473
  val_tire_ratio: 0.9662339646615248
  val_stop_time_s: 0.008749999999999999
  val_objective: 34.22230492625771
