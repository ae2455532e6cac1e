# A paper-plant specialist of distill/mpc_sensors_ar (docs/distillation.md): the same
# teacher (the fast MPC without preview, its road predicted by an AR(2) fit of the road
# driven), the same student inputs (sensors, strut gas pressure, 16 observations side by
# side) and fit, on the paper plant only, with three times the episodes per plant, strut and
# load of each round (6 default roads, 6 ISO 8608 roads and 18 stratified sines of 10 s:
# 120 episodes a round). The refit study of distill/mpc_sensors_ar found that a wider,
# deeper or longer fit lowered the training error but not the held-out one; this recipe
# tests the other limit, the number of distinct episodes. The paper plant is the one whose
# teacher beats its best law on validation (+4.57 points, paired); rounds are scored on the
# paper plant's half of the validation split.
#   hps-gym distill --config distill/mpc_sensors_ar_paper --out runs/distill-sensors-ar-paper
HPSQuarterCar-v0:
  teacher: {horizon: 20, preview: false, solver: sqp, iterations: 3, road_tau: 0.1,
            road_window: 100, road_ridge: 0.001}
  env_kwargs:
    observation: sensors
    strut_pressure: true
  frame_stack: 16
  plants: [paper]
  rounds: 4
  beta: [1.0, 0.5, 0.25, 0.0]
  n_default: 6
  n_iso: 6
  n_sine: 18
  road_seed: 20240
  payload_fraction: 0.33
  duration: 10.0
  net_arch: [128, 128]
  fit: {epochs: 30, batch_size: 512, learning_rate: 0.001, weight_decay: 0.0,
        validation_fraction: 0.1}
  seed: 0
  workers: 2
  validation_seeds: 2
