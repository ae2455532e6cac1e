algo: sbx_td3
seed: 1
num_timesteps: 200000
wall_time_s: 880.0
steps_per_s: 227.3
process_cpu_time_s: 849.3
gradient_updates: 198000
updates_per_s: 225.0
update_to_data: 0.99
final:
  val_reward: -1024.3513726546737
  val_wk_ratio: 0.49604364404411677
  val_tire_ratio: 1.0584539524370011
  val_stop_time_s: 0.10250000000000005
  val_objective: 36.98094663178256
best:
  timesteps: 50000.0
  val_reward: -1019.6953078009248
  val_wk_ratio: 0.49265148722644464
  val_tire_ratio: 1.059186307469832
  val_stop_time_s: 0.10291666666666673
  val_objective: 37.25390240283699
