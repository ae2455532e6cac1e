algo: sbx_td3
seed: 2
num_timesteps: 1000000
wall_time_s: 1290.2
steps_per_s: 775.1
process_cpu_time_s: 1057.2
gradient_updates: 998000
updates_per_s: 773.6
update_to_data: 0.998
final:
  val_reward: -930.3823049727575
  val_wk_ratio: 0.5394511669985047
  val_tire_ratio: 0.9525039207588399
  val_stop_time_s: 0.025208333333333343
  val_objective: 42.632410955528634
best:
  timesteps: 600000.0
  val_reward: -928.2569299319562
  val_wk_ratio: 0.5388296041144084
  val_tire_ratio: 0.9563221812860023
  val_stop_time_s: 0.032500000000000015
  val_objective: 43.00300371268927
