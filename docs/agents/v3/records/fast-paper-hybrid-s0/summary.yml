algo: sbx_td3
seed: 0
num_timesteps: 200000
wall_time_s: 899.3
steps_per_s: 222.4
process_cpu_time_s: 516.7
gradient_updates: 198000
updates_per_s: 220.2
update_to_data: 0.99
final:
  val_reward: -933.8874981781919
  val_wk_ratio: 0.5156098616861641
  val_tire_ratio: 0.9638013762212972
  val_stop_time_s: 0.04458333333333336
  val_objective: 42.658278185038945
best:
  timesteps: 125000.0
  val_reward: -922.501122073158
  val_wk_ratio: 0.5185476825112643
  val_tire_ratio: 0.9614236060768514
  val_stop_time_s: 0.038541666666666675
  val_objective: 43.40419542833806
