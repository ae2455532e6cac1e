algo: sbx_td3
seed: 1
num_timesteps: 1000000
wall_time_s: 1653.1
steps_per_s: 604.9
process_cpu_time_s: 1542.5
gradient_updates: 998000
updates_per_s: 603.7
update_to_data: 0.998
final:
  val_reward: -904.7440764364279
  val_wk_ratio: 0.5564345975047217
  val_tire_ratio: 0.9417011906617052
  val_stop_time_s: 0.03166666666666668
  val_objective: 44.66750900288658
best:
  timesteps: 500000.0
  val_reward: -903.8309788231235
  val_wk_ratio: 0.5577330829863821
  val_tire_ratio: 0.93905213791286
  val_stop_time_s: 0.03166666666666668
  val_objective: 44.71566088111924
