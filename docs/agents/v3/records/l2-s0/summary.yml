algo: td3
seed: 0
num_timesteps: 70000
wall_time_s: 645.7
steps_per_s: 108.4
process_cpu_time_s: 510.0
gradient_updates: 68000
updates_per_s: 105.3
update_to_data: 0.9714
final:
  val_reward: -909.4346895068138
  val_wk_ratio: 0.5539230207710056
  val_tire_ratio: 0.9465698530312538
  val_stop_time_s: 0.03458333333333335
  val_objective: 44.383380984881036
best:
  timesteps: 0.0
  val_reward: -904.4206665325755
  val_wk_ratio: 0.5526604455261003
  val_tire_ratio: 0.940988011163674
  val_stop_time_s: 0.03437500000000002
  val_objective: 44.64606839067184
