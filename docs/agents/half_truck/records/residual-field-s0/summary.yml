algo: sbx_td3
seed: 0
num_timesteps: 143992
wall_time_s: 2299.4
steps_per_s: 62.6
process_cpu_time_s: 25.2
gradient_updates: 141992
updates_per_s: 61.8
update_to_data: 0.9861
final:
  val_reward: -1019.2133369338327
  val_wk_ratio: 0.7066245560847578
  val_tire_ratio: 0.9575192239749984
  val_stop_time_s: 0.008749999999999999
  val_objective: 34.65660224064202
best:
  timesteps: 25000.0
  val_reward: -1019.5968132547829
  val_wk_ratio: 0.7100844108828598
  val_tire_ratio: 0.9588636416417046
  val_stop_time_s: 0.005
  val_objective: 35.05456427066145
