algo: sbx_td3
seed: 0
num_timesteps: 1000000
wall_time_s: 1569.9
steps_per_s: 637.0
process_cpu_time_s: 1460.6
gradient_updates: 998000
updates_per_s: 635.7
update_to_data: 0.998
final:
  val_reward: -917.3494741697774
  val_wk_ratio: 0.5382782378231099
  val_tire_ratio: 0.9552488693185514
  val_stop_time_s: 0.024791666666666674
  val_objective: 43.28831596992478
best:
  timesteps: 400000.0
  val_reward: -889.8674946031479
  val_wk_ratio: 0.5678313850248093
  val_tire_ratio: 0.9131739712933064
  val_stop_time_s: 0.011666666666666667
  val_objective: 44.87480356092152
