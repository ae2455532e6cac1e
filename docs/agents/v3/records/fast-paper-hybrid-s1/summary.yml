algo: sbx_td3
seed: 1
num_timesteps: 200000
wall_time_s: 889.1
steps_per_s: 224.9
process_cpu_time_s: 508.2
gradient_updates: 198000
updates_per_s: 222.7
update_to_data: 0.99
final:
  val_reward: -925.6760547072032
  val_wk_ratio: 0.5179549853529215
  val_tire_ratio: 0.9596688686739467
  val_stop_time_s: 0.042083333333333355
  val_objective: 43.17408057929622
best:
  timesteps: 50000.0
  val_reward: -919.1046494495334
  val_wk_ratio: 0.5224194112726023
  val_tire_ratio: 0.9527927372169213
  val_stop_time_s: 0.04104166666666668
  val_objective: 43.50378659974306
