algo: sbx_td3
seed: 2
num_timesteps: 200000
wall_time_s: 629.5
steps_per_s: 317.7
process_cpu_time_s: 438.7
gradient_updates: 198000
updates_per_s: 314.5
update_to_data: 0.99
final:
  val_reward: -869.1863613233745
  val_wk_ratio: 0.6092053331110693
  val_tire_ratio: 0.8739064678320698
  val_stop_time_s: 0.017708333333333336
  val_objective: 44.531437956775584
best:
  timesteps: 150000.0
  val_reward: -866.3155131279746
  val_wk_ratio: 0.6106608793723808
  val_tire_ratio: 0.8717917106801405
  val_stop_time_s: 0.015833333333333335
  val_objective: 44.72841963961944
