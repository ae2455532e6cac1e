algo: td3
seed: 2
num_timesteps: 70000
wall_time_s: 477.6
steps_per_s: 146.6
process_cpu_time_s: 462.0
gradient_updates: 68000
updates_per_s: 142.4
update_to_data: 0.9714
final:
  val_reward: -910.0908197323934
  val_wk_ratio: 0.5536985610948567
  val_tire_ratio: 0.9419414253056967
  val_stop_time_s: 0.03541666666666668
  val_objective: 44.28858007960275
best:
  timesteps: 28000.0
  val_reward: -901.5551804019242
  val_wk_ratio: 0.5557170605857467
  val_tire_ratio: 0.9348915007626738
  val_stop_time_s: 0.034166666666666685
  val_objective: 44.813561659361966
