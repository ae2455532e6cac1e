algo: sbx_td3
seed: 1
num_timesteps: 200000
wall_time_s: 646.7
steps_per_s: 309.3
process_cpu_time_s: 446.5
gradient_updates: 198000
updates_per_s: 306.2
update_to_data: 0.99
final:
  val_reward: -868.1411404817327
  val_wk_ratio: 0.6092811221021396
  val_tire_ratio: 0.8723423756426177
  val_stop_time_s: 0.017708333333333336
  val_objective: 44.60958167346768
best:
  timesteps: 200000.0
  val_reward: -868.1411404817327
  val_wk_ratio: 0.6092811221021396
  val_tire_ratio: 0.8723423756426177
  val_stop_time_s: 0.017708333333333336
  val_objective: 44.60958167346768
