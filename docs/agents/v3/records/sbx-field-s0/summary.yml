algo: sbx_td3
seed: 0
num_timesteps: 1000000
wall_time_s: 2519.4
steps_per_s: 396.9
process_cpu_time_s: 1639.6
gradient_updates: 998000
updates_per_s: 396.1
update_to_data: 0.998
final:
  val_reward: -870.5955255674345
  val_wk_ratio: 0.6089651588961745
  val_tire_ratio: 0.8753676204740214
  val_stop_time_s: 0.016875000000000005
  val_objective: 44.448365629411704
best:
  timesteps: 650000.0
  val_reward: -867.9629445513436
  val_wk_ratio: 0.6091258610989932
  val_tire_ratio: 0.8728325418086632
  val_stop_time_s: 0.016875000000000005
  val_objective: 44.6203135438486
