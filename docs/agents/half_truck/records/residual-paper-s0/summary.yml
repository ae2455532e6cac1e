algo: sbx_td3
seed: 0
num_timesteps: 200000
wall_time_s: 872.2
steps_per_s: 229.3
process_cpu_time_s: 829.3
gradient_updates: 198000
updates_per_s: 227.0
update_to_data: 0.99
final:
  val_reward: -1024.353120548413
  val_wk_ratio: 0.49387518585222323
  val_tire_ratio: 1.0614462003743996
  val_stop_time_s: 0.10083333333333339
  val_objective: 36.987173685774394
best:
  timesteps: 25000.0
  val_reward: -1011.2835130828704
  val_wk_ratio: 0.48885981253624794
  val_tire_ratio: 1.0542862173827288
  val_stop_time_s: 0.0954166666666667
  val_objective: 37.85582959453195
