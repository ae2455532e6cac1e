algo: sbx_td3
seed: 1
num_timesteps: 1000000
wall_time_s: 1319.7
steps_per_s: 757.7
process_cpu_time_s: 1073.1
gradient_updates: 998000
updates_per_s: 756.2
update_to_data: 0.998
final:
  val_reward: -965.34241878358
  val_wk_ratio: 0.5602487834188815
  val_tire_ratio: 0.9637129015564166
  val_stop_time_s: 0.029583333333333347
  val_objective: 40.68025017275348
best:
  timesteps: 200000.0
  val_reward: -956.3656296823907
  val_wk_ratio: 0.5798811687803908
  val_tire_ratio: 0.9349326948977321
  val_stop_time_s: 0.034166666666666685
  val_objective: 41.216736533474695
