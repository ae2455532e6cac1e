algo: td3
seed: 1
num_timesteps: 70000
wall_time_s: 467.7
steps_per_s: 149.7
process_cpu_time_s: 453.6
gradient_updates: 68000
updates_per_s: 145.4
update_to_data: 0.9714
final:
  val_reward: -910.7767465795481
  val_wk_ratio: 0.5610679394172887
  val_tire_ratio: 0.934690627241295
  val_stop_time_s: 0.03437500000000002
  val_objective: 44.35404458754798
best:
  timesteps: 0.0
  val_reward: -904.4206665325755
  val_wk_ratio: 0.5526604455261003
  val_tire_ratio: 0.940988011163674
  val_stop_time_s: 0.03437500000000002
  val_objective: 44.64606839067184
