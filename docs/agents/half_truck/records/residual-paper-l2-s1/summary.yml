algo: sbx_td3
seed: 1
num_timesteps: 200000
wall_time_s: 3028.9
steps_per_s: 66.0
process_cpu_time_s: 843.1
gradient_updates: 198000
updates_per_s: 65.4
update_to_data: 0.99
final:
  val_reward: -944.378741588911
  val_wk_ratio: 0.49043530236561717
  val_tire_ratio: 1.0001660005535122
  val_stop_time_s: 0.07416666666666671
  val_objective: 42.554786483024415
best:
  timesteps: 200000.0
  val_reward: -944.378741588911
  val_wk_ratio: 0.49043530236561717
  val_tire_ratio: 1.0001660005535122
  val_stop_time_s: 0.07416666666666671
  val_objective: 42.554786483024415
