# DAgger distillation of the fast MPC without preview into a sensors-only policy
# (docs/distillation.md). The student observes what a truck can measure without a road
# sensor: the strut's sensors, the strut gas pressure (the payload monitor's transducer),
# no road preview, and its last 8 observations (its history is all it has to infer the
# road from). The teacher is hps_gym.optimal.MPC(solver="sqp", preview=False, horizon=20)
# with the full state and the road held flat over its horizon, so the student imitates a
# controller that, like it, does not see the road ahead. Roads, rounds, mixing and fit
# as distill/mpc_preview_v2 except the size of a round, cut to fit one labelling process
# at nice 19 on a shared 2-core machine: at about 15 s of wall time per 10 s episode
# (measured with the machine at load 2.6) the v2 rounds (11 roads per plant, strut and
# load) would take 90 min, and at load 6 the process got a few per cent of a core. So
# every round has 6 roads (1 default, 1 ISO 8608, 4 stratified sines: 48 episodes a
# round) of 5 s (duration: 5.0). Labels come from the benchmark's training road set
# only; rounds are scored on the validation split.
#   hps-gym distill --config distill/mpc_sensors --out runs/distill-sensors
HPSQuarterCar-v0:
  teacher: {horizon: 20, preview: false, solver: sqp, iterations: 3}
  env_kwargs:
    observation: sensors
    strut_pressure: true
  frame_stack: 8
  plants: [paper, field]
  rounds: 4
  beta: [1.0, 0.5, 0.25, 0.0]
  n_default: 1
  n_iso: 1
  n_sine: 4
  road_seed: 20240
  payload_fraction: 0.33
  duration: 5.0
  net_arch: [128, 128]
  fit: {epochs: 30, batch_size: 512, learning_rate: 0.001, weight_decay: 0.0,
        validation_fraction: 0.1}
  seed: 0
  workers: 1
  validation_seeds: 2
