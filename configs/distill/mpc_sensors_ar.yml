# DAgger distillation of the fast MPC without preview, its road predicted by an AR(2) fit of
# the road driven, into a sensors-only policy (docs/distillation.md). The student observes
# what a truck can measure without a road sensor: the strut's sensors, the strut gas
# pressure (the payload monitor's transducer), no road preview, and its last 16
# observations. The teacher is hps_gym.optimal.MPC(solver="sqp", preview=False,
# horizon=20) with the full state; over its horizon it predicts the road by an AR(2) fit of
# the last 100 control steps driven, ridge 0.001 towards a rate decaying with 0.1 s: the
# road model picked on training roads by `python -m agents.distill.road_model`
# (docs/agents/distill/road_model.json). The teacher holding the road flat (distill/
# mpc_sensors) scored below the best law on the paper plant's sines; this one does not on
# the training roads. The history is twice distill/mpc_sensors' (the teacher reads 1 s of
# road; 16 steps are 0.16 s of it, plus the leaky body-velocity estimate). Rounds:
# per plant, strut and load 2 default roads, 2 ISO 8608 roads and 6 stratified sines of
# 10 s (80 episodes a round); labels from the benchmark's training road set only; rounds
# scored on the validation split.
#   hps-gym distill --config distill/mpc_sensors_ar --out runs/distill-sensors-ar
HPSQuarterCar-v0:
  teacher: {horizon: 20, preview: false, solver: sqp, iterations: 3, road_tau: 0.1,
            road_window: 100, road_ridge: 0.001}
  env_kwargs:
    observation: sensors
    strut_pressure: true
  frame_stack: 16
  plants: [paper, field]
  rounds: 4
  beta: [1.0, 0.5, 0.25, 0.0]
  n_default: 2
  n_iso: 2
  n_sine: 6
  road_seed: 20240
  payload_fraction: 0.33
  duration: 10.0
  net_arch: [128, 128]
  fit: {epochs: 30, batch_size: 512, learning_rate: 0.001, weight_decay: 0.0,
        validation_fraction: 0.1}
  seed: 0
  workers: 2
  validation_seeds: 2
