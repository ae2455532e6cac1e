algo: sbx_td3
seed: 2
num_timesteps: 1000000
wall_time_s: 1596.5
steps_per_s: 626.4
process_cpu_time_s: 1475.8
gradient_updates: 998000
updates_per_s: 625.1
update_to_data: 0.998
final:
  val_reward: -907.7371950143933
  val_wk_ratio: 0.5559114013239009
  val_tire_ratio: 0.9431713525833323
  val_stop_time_s: 0.032500000000000015
  val_objective: 44.48122544814066
best:
  timesteps: 350000.0
  val_reward: -903.0594640951094
  val_wk_ratio: 0.5518039726404477
  val_tire_ratio: 0.9412709662192841
  val_stop_time_s: 0.03395833333333335
  val_objective: 44.718035848682604
