teacher:
  horizon: 20
  preview: false
  solver: sqp
  iterations: 3
  compiled: true
  road_tau: 0.1
  road_window: 100
  road_ridge: 0.001
env_kwargs:
  observation: sensors
  strut_pressure: true
frame_stack: 16
plants:
- paper
rounds: 4
beta:
- 1.0
- 0.5
- 0.25
- 0.0
n_default: 6
n_iso: 6
n_sine: 18
road_seed: 20240
payload_fraction: 0.33
duration: 10.0
net_arch:
- 128
- 128
fit:
  epochs: 30
  batch_size: 512
  learning_rate: 0.001
  weight_decay: 0.0
  validation_fraction: 0.1
seed: 0
workers: 2
validation_seeds: 2
