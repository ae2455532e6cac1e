algo: sbx_td3
seed: 0
num_timesteps: 200000
wall_time_s: 947.8
steps_per_s: 211.0
process_cpu_time_s: 646.6
gradient_updates: 198000
updates_per_s: 208.9
update_to_data: 0.99
final:
  val_reward: -945.7808667169352
  val_wk_ratio: 0.574968779556572
  val_tire_ratio: 0.989341172471716
  val_stop_time_s: 0.07250000000000005
  val_objective: 43.12788665454866
best:
  timesteps: 50000.0
  val_reward: -919.0385699251625
  val_wk_ratio: 0.5466321480309166
  val_tire_ratio: 0.9961161086102805
  val_stop_time_s: 0.06000000000000003
  val_objective: 44.35748768831746
