algo: td3
seed: 0
num_timesteps: 300000
wall_time_s: 2985.4
steps_per_s: 100.5
process_cpu_time_s: 528.6
gradient_updates: 148000
updates_per_s: 49.6
update_to_data: 0.4933
final:
  val_reward: -1684.4083920695439
  val_wk_ratio: 0.699414972952274
  val_tire_ratio: 1.2993508542822891
  val_stop_time_s: 0.1245833333333334
  val_objective: -6.4730430653447355
best:
  timesteps: 230000.0
  val_reward: -1344.5042787490615
  val_wk_ratio: 0.6736470698159307
  val_tire_ratio: 1.2092336134341006
  val_stop_time_s: 0.07000000000000003
  val_objective: 15.622994840446259
