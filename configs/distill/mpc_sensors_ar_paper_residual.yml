# The residual twin of distill/mpc_sensors_ar_paper (docs/distillation.md): the student is
# clip(mixed_sh_add(obs) + 2 net(obs), -1, 1) with the paper plant's tuned gains, its
# network fitted to the teacher's action minus the law's, so that where the network is
# unsure the student stays near the law (the teacher beats the law by only +0.74 points on
# the validation bumps). Everything else is distill/mpc_sensors_ar_paper's: the teacher
# (the fast MPC without preview, its road predicted by an AR(2) fit of the road driven), the
# inputs (sensors, strut gas pressure, 16 observations side by side), the fit, and the 120
# paper-plant episodes of every round; round 0 (the teacher plays every step) labels the
# same episodes as that recipe's round 0.
#   hps-gym distill --config distill/mpc_sensors_ar_paper_residual \
#       --out runs/distill-sensors-ar-paper-residual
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
  residual: {law: mixed_sh_add, scale: 2.0}
