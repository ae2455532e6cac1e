algo: sbx_td3
seed: 0
num_timesteps: 1000000
wall_time_s: 1656.1
steps_per_s: 603.8
process_cpu_time_s: 1547.8
gradient_updates: 998000
updates_per_s: 602.6
update_to_data: 0.998
final:
  val_reward: -907.8117407292002
  val_wk_ratio: 0.5546710471417419
  val_tire_ratio: 0.9435052570081206
  val_stop_time_s: 0.033125000000000016
  val_objective: 44.456452792338176
best:
  timesteps: 100000.0
  val_reward: -900.0659836047463
  val_wk_ratio: 0.5553317971223284
  val_tire_ratio: 0.940815142562462
  val_stop_time_s: 0.03041666666666668
  val_objective: 44.922801150173854
