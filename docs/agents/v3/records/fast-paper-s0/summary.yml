algo: td3
seed: 0
num_timesteps: 70000
wall_time_s: 672.7
steps_per_s: 104.1
process_cpu_time_s: 484.3
gradient_updates: 68000
updates_per_s: 101.1
update_to_data: 0.9714
final:
  val_reward: -909.18037842469
  val_wk_ratio: 0.5584661159734239
  val_tire_ratio: 0.9414201562816604
  val_stop_time_s: 0.03375000000000001
  val_objective: 44.35073042341859
best:
  timesteps: 0.0
  val_reward: -904.4206665325755
  val_wk_ratio: 0.5526604455261003
  val_tire_ratio: 0.940988011163674
  val_stop_time_s: 0.03437500000000002
  val_objective: 44.64606839067184
