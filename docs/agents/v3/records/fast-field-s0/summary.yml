algo: sbx_td3
seed: 0
num_timesteps: 200000
wall_time_s: 641.6
steps_per_s: 311.7
process_cpu_time_s: 444.0
gradient_updates: 198000
updates_per_s: 308.6
update_to_data: 0.99
final:
  val_reward: -869.3694546438143
  val_wk_ratio: 0.6103812705426755
  val_tire_ratio: 0.8726884048769558
  val_stop_time_s: 0.017708333333333336
  val_objective: 44.56722744842218
best:
  timesteps: 125000.0
  val_reward: -865.8100822975463
  val_wk_ratio: 0.6098787336781294
  val_tire_ratio: 0.8704708650596699
  val_stop_time_s: 0.017083333333333336
  val_objective: 44.7595512065142
