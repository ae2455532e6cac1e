algo: sbx_td3
seed: 0
num_timesteps: 200000
wall_time_s: 3065.2
steps_per_s: 65.2
process_cpu_time_s: 848.1
gradient_updates: 198000
updates_per_s: 64.6
update_to_data: 0.99
final:
  val_reward: -975.9001272419009
  val_wk_ratio: 0.48602863387663026
  val_tire_ratio: 1.0361288234449475
  val_stop_time_s: 0.0754166666666667
  val_objective: 40.24590271998188
best:
  timesteps: 25000.0
  val_reward: -958.6811337873156
  val_wk_ratio: 0.476614810517572
  val_tire_ratio: 1.028080231035721
  val_stop_time_s: 0.07541666666666672
  val_objective: 41.60039606520842
