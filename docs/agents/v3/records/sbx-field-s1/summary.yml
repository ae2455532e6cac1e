algo: sbx_td3
seed: 1
num_timesteps: 1000000
wall_time_s: 2472.6
steps_per_s: 404.4
process_cpu_time_s: 1626.8
gradient_updates: 998000
updates_per_s: 403.6
update_to_data: 0.998
final:
  val_reward: -870.4399051318745
  val_wk_ratio: 0.610254084296676
  val_tire_ratio: 0.873838782885966
  val_stop_time_s: 0.018125000000000002
  val_objective: 44.4857455261566
best:
  timesteps: 450000.0
  val_reward: -868.7670851636199
  val_wk_ratio: 0.6085949639036139
  val_tire_ratio: 0.87347356889509
  val_stop_time_s: 0.017708333333333336
  val_objective: 44.56368117312852
