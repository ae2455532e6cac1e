algo: sbx_td3
seed: 2
num_timesteps: 1000000
wall_time_s: 2548.4
steps_per_s: 392.4
process_cpu_time_s: 1662.1
gradient_updates: 998000
updates_per_s: 391.6
update_to_data: 0.998
final:
  val_reward: -870.6675573716321
  val_wk_ratio: 0.6096082268573628
  val_tire_ratio: 0.874494628320984
  val_stop_time_s: 0.017083333333333336
  val_objective: 44.478525306084556
best:
  timesteps: 150000.0
  val_reward: -867.4558951933521
  val_wk_ratio: 0.6098967240595422
  val_tire_ratio: 0.8726507222659761
  val_stop_time_s: 0.016875
  val_objective: 44.64960228821
