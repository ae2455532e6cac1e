algo: sbx_td3
seed: 2
num_timesteps: 200000
wall_time_s: 910.4
steps_per_s: 219.7
process_cpu_time_s: 513.9
gradient_updates: 198000
updates_per_s: 217.5
update_to_data: 0.99
final:
  val_reward: -926.8007008157441
  val_wk_ratio: 0.5156814564428854
  val_tire_ratio: 0.9629792144820061
  val_stop_time_s: 0.041875000000000016
  val_objective: 43.0501308975148
best:
  timesteps: 50000.0
  val_reward: -916.4186137068164
  val_wk_ratio: 0.5201994317341606
  val_tire_ratio: 0.9577957929943164
  val_stop_time_s: 0.03770833333333335
  val_objective: 43.78395506941482
